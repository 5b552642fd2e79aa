#pragma once
// SHA-256 (FIPS 180-4) as lower-case hex: the identity of a specification, and
// of a model file, in the results store.
#include <string>
#include <string_view>

namespace stancesweep::spec {

std::string sha256_hex(std::string_view bytes);

// Of the file's bytes; an unreadable file is an InputError naming it.
std::string sha256_hex_of_file(const std::string& path);

}  // namespace stancesweep::spec
