#include "app/cli/args.h"

#include <cctype>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "framework/core/error.h"

namespace lp::cli {

Args::Args(std::string command, std::string usage, std::string summary)
    : command_(std::move(command)), usage_(std::move(usage)), summary_(std::move(summary)) {}

void Args::option(const std::string& name, const std::string& metavar, const std::string& help,
                  const std::string& default_text) {
  specs_[name] = {Kind::Value, metavar, help, default_text};
  order_.push_back(name);
}
void Args::repeated(const std::string& name, const std::string& metavar, const std::string& help) {
  specs_[name] = {Kind::Repeated, metavar, help, ""};
  order_.push_back(name);
}
void Args::multi(const std::string& name, const std::string& metavar, const std::string& help) {
  specs_[name] = {Kind::Multi, metavar, help, ""};
  order_.push_back(name);
}
void Args::flag(const std::string& name, const std::string& help) {
  specs_[name] = {Kind::Flag, "", help, ""};
  order_.push_back(name);
}
void Args::positional(const std::string& name, const std::string& help, bool required) {
  positional_specs_.emplace_back(name, help);
  positional_required_.push_back(required);
}

namespace {
Args::Listing* g_listing = nullptr;  // set only by `lightplan completion`, on the main thread
}  // namespace

void Args::set_listing(Listing* listing) { g_listing = listing; }

void Args::list_for_completion() const {
  for (const std::string& name : order_) {
    const bool valued = specs_.at(name).kind != Kind::Flag;
    (valued ? g_listing->valued : g_listing->flags).push_back("--" + name);
    if (name == "output") g_listing->valued.push_back("-o");
  }
}

// "--name", "--name=value", "--name value" or "--name v1 v2 ..." at argv[i]; i ends on the last
// argument taken.
void Args::take_long_option(int argc, char** argv, int& i) {
  std::string name = std::string(argv[i]).substr(2), value;
  bool inline_value = false;
  if (auto eq = name.find('='); eq != std::string::npos) {
    value = name.substr(eq + 1);
    name = name.substr(0, eq);
    inline_value = true;
  }
  auto it = specs_.find(name);
  if (it == specs_.end())
    fail_input(command_, "unknown option --" + name + " (see 'lightplan " + command_ + " --help')");
  const Spec& s = it->second;
  if (s.kind == Kind::Flag) {
    if (inline_value) fail_input(command_, "--" + name + " takes no value");
    values_[name].push_back("1");
    return;
  }
  if (s.kind == Kind::Multi && !inline_value) {
    int taken = 0;
    // Up to the next option: "--x" or a short one like "-o" (a lone "-" or a negative
    // number is a value).
    auto is_option = [](const std::string& t) {
      return t.size() > 1 && t[0] == '-' && !(std::isdigit(static_cast<unsigned char>(t[1])) || t[1] == '.');
    };
    while (i + 1 < argc && !is_option(argv[i + 1])) {
      values_[name].push_back(argv[++i]);
      ++taken;
    }
    if (taken == 0) fail_input(command_, "--" + name + " needs at least one " + s.metavar);
    return;
  }
  if (!inline_value) {
    if (i + 1 >= argc) fail_input(command_, "--" + name + " needs a value (" + s.metavar + ")");
    value = argv[++i];
  }
  if (s.kind == Kind::Value && values_.count(name)) fail_input(command_, "--" + name + " given twice");
  values_[name].push_back(value);
}

// The one short option, "-o VALUE"; anything else that looks like an option is refused.
void Args::take_short_option(int argc, char** argv, int& i) {
  const std::string a = argv[i];
  if (a == "-o" && specs_.count("output")) {
    if (i + 1 >= argc) fail_input(command_, "-o needs a value (" + specs_["output"].metavar + ")");
    if (values_.count("output")) fail_input(command_, "-o given twice");
    values_["output"].push_back(argv[++i]);
    return;
  }
  fail_input(command_, "unknown option " + a + " (see 'lightplan " + command_ + " --help')");
}

bool Args::parse(int argc, char** argv, int first) {
  if (g_listing) {
    list_for_completion();
    return false;
  }
  std::size_t next_positional = 0;
  bool only_positionals = false;
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (!only_positionals && a == "--") {
      only_positionals = true;
      continue;
    }
    if (!only_positionals && (a == "--help" || a == "-h")) {
      std::fputs(help().c_str(), stdout);
      return false;
    }
    if (!only_positionals && a.size() > 2 && a.rfind("--", 0) == 0) {
      take_long_option(argc, argv, i);
      continue;
    }
    if (!only_positionals && a.size() > 1 && a[0] == '-' && !(a.size() > 1 && (std::isdigit(a[1]) || a[1] == '.'))) {
      take_short_option(argc, argv, i);
      continue;
    }
    if (next_positional < positional_specs_.size()) {
      positionals_[positional_specs_[next_positional++].first] = a;
    } else if (allow_extra_) {
      extra_.push_back(a);
    } else {
      fail_input(command_, "unexpected argument '" + a + "' (see 'lightplan " + command_ + " --help')");
    }
  }
  for (std::size_t p = next_positional; p < positional_specs_.size(); ++p) {
    if (positional_required_[p])
      fail_input(command_, "missing " + positional_specs_[p].first + " (see 'lightplan " + command_ + " --help')");
  }
  return true;
}

bool Args::has(const std::string& name) const { return values_.count(name) > 0; }
bool Args::flag_set(const std::string& name) const { return values_.count(name) > 0; }

std::string Args::get(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second.back();
}

std::vector<std::string> Args::all(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

std::string Args::pos(const std::string& name, const std::string& fallback) const {
  auto it = positionals_.find(name);
  return it == positionals_.end() ? fallback : it->second;
}

long long Args::get_int(const std::string& name, long long fallback) const {
  if (!has(name)) return fallback;
  const std::string v = get(name);
  std::size_t used = 0;
  long long r = 0;
  try {
    r = std::stoll(v, &used);
  } catch (const std::out_of_range&) {
    fail_input("--" + name,
               "'" + v + "' is out of range (integers here are at most " + std::to_string(LLONG_MAX) + ")");
  } catch (...) {
    used = 0;
  }
  if (used != v.size() || v.empty()) fail_input("--" + name, "'" + v + "' is not an integer");
  return r;
}

double Args::get_double(const std::string& name, double fallback) const {
  if (!has(name)) return fallback;
  const std::string v = get(name);
  // strtod, not stod: stod throws on a result too small for a normal double ("1e-320"), which is
  // a fine number (subnormal, or 0).
  char* end = nullptr;
  const double r = std::strtod(v.c_str(), &end);
  if (v.empty() || end != v.c_str() + v.size() || std::isspace(static_cast<unsigned char>(v[0])))
    fail_input("--" + name, "'" + v + "' is not a number");
  if (!std::isfinite(r)) fail_input("--" + name, "'" + v + "' is not a finite number");
  return r;
}

std::string Args::help() const {
  std::ostringstream h;
  h << "usage: " << usage_ << "\n\n" << summary_ << "\n";
  if (!positional_specs_.empty()) {
    h << "\narguments:\n";
    for (const auto& [name, text] : positional_specs_) {
      std::string left = "  " + name;
      if (left.size() < 26) left.resize(26, ' ');
      else
        left.append("\n").append(
            26, ' ');  // not "\n" + string(26, ' '): GCC 12's -Warray-bounds false positive (bug 105329)
      h << left << text << "\n";
    }
  }
  h << "\noptions:\n";
  for (const auto& name : order_) {
    const Spec& s = specs_.at(name);
    std::string left = "  --" + name;
    if (name == "output") left = "  -o, --output";
    if (s.kind != Kind::Flag) left += " " + s.metavar;
    if (s.kind == Kind::Multi) left += "...";
    if (left.size() < 26) left.resize(26, ' ');
    else
      left.append("\n").append(26,
                               ' ');  // not "\n" + string(26, ' '): GCC 12's -Warray-bounds false positive (bug 105329)
    h << left << s.help;
    if (!s.default_text.empty()) h << " (default: " << s.default_text << ")";
    if (s.kind == Kind::Repeated) h << " (repeatable)";
    h << "\n";
  }
  h << "  -h, --help              show this help\n";
  return h.str();
}

}  // namespace lp::cli
