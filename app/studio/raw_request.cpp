#include "app/studio/raw_request.h"

// last: see http.h
#include "app/studio/http.h"

namespace lp::studio {

ApiRequest parse_raw_request(const std::string& text) {
  const std::size_t eol = text.find('\n');
  const std::string line = text.substr(0, eol);
  ApiRequest r;
  const std::size_t space = line.find(' ');
  r.method = line.substr(0, space);
  const std::string target = space == std::string::npos ? "/" : line.substr(space + 1);
  const std::size_t q = target.find('?');
  r.path = httplib::detail::decode_url(target.substr(0, q), false);
  if (q != std::string::npos) {
    httplib::Params params;
    httplib::detail::parse_query_text(target.substr(q + 1), params);
    r.params.insert(params.begin(), params.end());
  }
  if (eol != std::string::npos) r.body = text.substr(eol + 1);
  return r;
}

}  // namespace lp::studio
