#include "runner/spec/sha256.h"

#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "tests/support/test_paths.h"

namespace stancesweep::spec {
namespace {

// Expected digests are the published FIPS 180-4 / NIST example vectors.
TEST(Sha256, MatchesTheNistVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, OfAFileIsOfItsBytes) {
  std::string path = test::temp_dir("sha256") + "/abc.txt";
  test::write_text(path, "abc");
  EXPECT_EQ(sha256_hex_of_file(path), sha256_hex("abc"));
  EXPECT_THROW(sha256_hex_of_file(path + ".missing"), InputError);
}

}  // namespace
}  // namespace stancesweep::spec
