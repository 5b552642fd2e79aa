#pragma once
// Include Simbody through this header only.
//
// Debian's Simbody 3.7 headers do not compile as C++20: their index classes
// convert to int and compare only against built-in integers, so `a == b` on two
// indices has two equally good rewritten candidates in C++20 and is ambiguous.
// We redefine the macro that declares those classes before any of them is
// declared. The replacement has the same layout (one int), the same members and
// the same meaning, and adds the comparison of two indices that C++20 needs.
//
// GCC 12 also reports -Warray-bounds false positives inside Simbody's Vec/Mat
// templates (Rotation's identity constructor writes a strided diagonal); the
// pragma below silences them for Simbody's header lines only.
//
// Debian builds Simbody without NDEBUG, and some Simbody classes (State's cache
// entries) have extra members unless NDEBUG is defined. Code that includes
// Simbody must therefore be compiled without NDEBUG too, or the two sides
// disagree about object layouts (cmake/StanceSweepOptions.cmake removes it).
#ifdef NDEBUG
#error "Simbody headers must be compiled without NDEBUG to match Debian's libSimTK (see core/common/simbody.h)"
#endif
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <SimTKcommon/internal/common.h>

#include <concepts>
#include <limits>

namespace stancesweep::simbody_compat {

template <class Self>
class IndexBase {
 public:
  using size_type = int;
  using difference_type = int;

  IndexBase() = default;
  explicit IndexBase(int i) : ix_(i) {}  // also takes other index types, through int
  template <std::integral I>
  explicit IndexBase(I i) : ix_(int(i)) {}

  operator int() const { return ix_; }
  bool isValid() const { return ix_ >= 0; }
  bool isValidExtended() const { return ix_ >= -1; }
  void invalidate() { ix_ = SimTK::InvalidIndex; }
  void clear() { ix_ = SimTK::InvalidIndex; }

  friend bool operator==(const Self& a, const Self& b) { return a.ix_ == b.ix_; }
  template <std::integral I>
  bool operator==(I i) const { return ix_ == int(i); }
  template <std::integral I>
  bool operator<(I i) const { return ix_ < int(i); }
  template <std::integral I>
  bool operator>(I i) const { return ix_ > int(i); }
  template <std::integral I>
  bool operator<=(I i) const { return ix_ <= int(i); }
  template <std::integral I>
  bool operator>=(I i) const { return ix_ >= int(i); }

  const Self& operator++() { ++ix_; return self(); }
  Self operator++(int) { ++ix_; return Self(ix_ - 1); }
  const Self& operator--() { --ix_; return self(); }
  Self operator--(int) { --ix_; return Self(ix_ + 1); }
  Self next() const { return Self(ix_ + 1); }
  Self prev() const { return Self(ix_ - 1); }
  template <std::integral I>
  Self& operator+=(I i) { ix_ += int(i); return self(); }
  template <std::integral I>
  Self& operator-=(I i) { ix_ -= int(i); return self(); }

  static const Self& Invalid() {
    static const Self invalid;
    return invalid;
  }
  template <std::integral I>
  static bool isValid(I i) { return i >= 0 && (long long)i <= std::numeric_limits<int>::max(); }
  template <std::integral I>
  static bool isValidExtended(I i) { return (long long)i >= -1 && (long long)i <= std::numeric_limits<int>::max(); }
  static size_type max_size() { return std::numeric_limits<int>::max(); }

 private:
  Self& self() { return static_cast<Self&>(*this); }
  int ix_ = SimTK::InvalidIndex;
};

}  // namespace stancesweep::simbody_compat

#undef SimTK_DEFINE_AND_EXPORT_UNIQUE_LOCAL_INDEX_TYPE
#define SimTK_DEFINE_AND_EXPORT_UNIQUE_LOCAL_INDEX_TYPE(EXPORT, PARENT, SEP, NAME)          \
  class EXPORT NAME : public ::stancesweep::simbody_compat::IndexBase<NAME> {               \
   public:                                                                                  \
    using ::stancesweep::simbody_compat::IndexBase<NAME>::IndexBase;                        \
    NAME() = default;                                                                       \
  };

#include <Simbody.h>
#pragma GCC diagnostic pop
