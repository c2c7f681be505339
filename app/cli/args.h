#pragma once
// A small command-line parser: long options with or without a value, repeatable options,
// positionals, and a generated --help. Errors are InputErrors naming the flag.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lp::cli {

class Args {
 public:
  // `usage` is the synopsis line, `summary` one paragraph printed under it.
  Args(std::string command, std::string usage, std::string summary);

  // An option that takes a value ("--guide G"). `metavar` names the value in --help.
  void option(const std::string& name, const std::string& metavar, const std::string& help,
              const std::string& default_text = "");
  // An option that may be given many times ("--set a=b --set c=d").
  void repeated(const std::string& name, const std::string& metavar, const std::string& help);
  // An option that takes several values up to the next option ("--shapes a b c").
  void multi(const std::string& name, const std::string& metavar, const std::string& help);
  void flag(const std::string& name, const std::string& help);
  void positional(const std::string& name, const std::string& help, bool required = true);
  // Everything else after the positionals ends up in extra() instead of being an error.
  void allow_extra_positionals() { allow_extra_ = true; }

  // Returns false if --help was asked for (help already printed to stdout).
  bool parse(int argc, char** argv, int first);

  bool has(const std::string& name) const;
  std::string get(const std::string& name, const std::string& fallback = "") const;
  std::vector<std::string> all(const std::string& name) const;
  bool flag_set(const std::string& name) const;
  std::string pos(const std::string& name, const std::string& fallback = "") const;
  const std::vector<std::string>& extra() const { return extra_; }

  long long get_int(const std::string& name, long long fallback) const;
  double get_double(const std::string& name, double fallback) const;

  std::string help() const;

  // What `lightplan completion` needs of a command: its options, and which of them take a value.
  // While a listing is set (set_listing), parse() fills it and returns false as for --help,
  // printing nothing; so the completion comes from the same declarations as --help.
  struct Listing {
    std::vector<std::string> flags;   // "--force"
    std::vector<std::string> valued;  // "--guide", "-o"
  };
  static void set_listing(Listing* listing);

 private:
  enum class Kind { Value, Repeated, Multi, Flag };
  struct Spec {
    Kind kind;
    std::string metavar, help, default_text;
  };
  void list_for_completion() const;
  void take_long_option(int argc, char** argv, int& i);
  void take_short_option(int argc, char** argv, int& i);
  std::string command_, usage_, summary_;
  std::vector<std::string> order_;
  std::map<std::string, Spec> specs_;
  std::vector<std::pair<std::string, std::string>> positional_specs_;
  std::vector<bool> positional_required_;
  bool allow_extra_ = false;
  std::map<std::string, std::vector<std::string>> values_;
  std::map<std::string, std::string> positionals_;
  std::vector<std::string> extra_;
};

}  // namespace lp::cli
