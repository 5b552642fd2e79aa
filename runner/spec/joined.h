#pragma once
// Items joined with a separator, for messages ("hill, srs"). Used instead of
// fmt::join, whose fmt 9 formatter trips a false -Wstringop-overflow in g++ 12.
#include <string>
#include <string_view>

namespace stancesweep::spec {

template <class Iterator>
std::string joined(Iterator first, Iterator last, std::string_view separator) {
  std::string text;
  for (Iterator it = first; it != last; ++it) {
    if (it != first) text += separator;
    text += *it;
  }
  return text;
}

template <class Range>
std::string joined(const Range& items, std::string_view separator) {
  return joined(std::begin(items), std::end(items), separator);
}

}  // namespace stancesweep::spec
