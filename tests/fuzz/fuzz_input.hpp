#pragma once
// Shared helpers of the libFuzzer targets in tests/fuzz/.
//
// ByteReader turns the fuzzer's bytes into doubles that reach every regime rcubic has to
// survive: a tag byte chooses between raw IEEE bits (NaN, inf, subnormals, anything), a table
// of special values, small "nice" numbers, and a mantissa with a decimal exponent in
// [1e-320, 1e308]. Past the end of the input every read returns 0.
//
// With RCUBIC_FUZZ_TRACE set in the environment, every decoded double is printed to stderr
// (to read a crash input: RCUBIC_FUZZ_TRACE=1 ./fuzz_x crash-...).
//
// fuzz_fail() prints what was violated and aborts, which libFuzzer reports as a crash and
// saves the input (the properties are checked in every build type; no assert()).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include <rcubic/mat3.hpp>
#include <rcubic/so3.hpp>
#include <rcubic/vec3.hpp>

namespace rcubic::fuzz {

[[noreturn]] inline void fuzz_fail(const char* what, double value = 0.0) {
  std::fprintf(stderr, "fuzz property violated: %s (value %.17g)\n", what, value);
  std::abort();
}

inline void require(bool ok, const char* what, double value = 0.0) {
  if (!ok) fuzz_fail(what, value);
}

class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  [[nodiscard]] std::size_t remaining() const noexcept { return size_ - pos_; }

  /// Prints a derived value (a time, an option) when tracing.
  void note(const char* what, double value) const {
    if (trace_) std::fprintf(stderr, "fuzz input: %s = %.17g\n", what, value);
  }

  std::uint8_t byte() noexcept { return pos_ < size_ ? data_[pos_++] : 0; }

  std::uint16_t u16() noexcept {
    const auto lo = byte();
    return static_cast<std::uint16_t>(lo | (byte() << 8));
  }

  double raw_double() noexcept {
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i)
      bits |= static_cast<std::uint64_t>(byte()) << (8 * i);
    double d = 0;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }

  /// Any double, finite or not, biased towards the values that break numerical code.
  double any_double() noexcept {
    const double d = decode_double();
    if (trace_) std::fprintf(stderr, "fuzz input: double %.17g\n", d);
    return d;
  }

  /// A finite double from any_double (non-finite values become 0).
  double finite_double() noexcept {
    const double d = any_double();
    return std::isfinite(d) ? d : 0.0;
  }

  Vec3<double> any_vec3() noexcept {
    return Vec3<double>{any_double(), any_double(), any_double()};
  }

 private:
  double decode_double() noexcept {
    const std::uint8_t tag = byte();
    switch (tag % 4) {
      case 0:
        return raw_double();
      case 1: {
        constexpr double specials[] = {0.0,
                                       -0.0,
                                       1.0,
                                       -1.0,
                                       std::numeric_limits<double>::infinity(),
                                       -std::numeric_limits<double>::infinity(),
                                       std::numeric_limits<double>::quiet_NaN(),
                                       std::numeric_limits<double>::max(),
                                       std::numeric_limits<double>::lowest(),
                                       std::numeric_limits<double>::min(),
                                       std::numeric_limits<double>::denorm_min(),
                                       std::numeric_limits<double>::epsilon(),
                                       1e150,
                                       1e-150,
                                       3.141592653589793,
                                       0.5};
        return specials[(tag / 4) % 16];
      }
      case 2:  // small "nice" numbers: k / 8, |k| <= 128
        return static_cast<double>(static_cast<std::int8_t>(byte())) / 8.0;
      default: {  // mantissa in [-1, 1] times 10^e, e in [-320, 308]
        const double mantissa = static_cast<double>(static_cast<std::int16_t>(u16())) / 32768.0;
        const int e = static_cast<int>(u16() % 629) - 320;
        return mantissa * std::pow(10.0, e);
      }
    }
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  bool trace_ = std::getenv("RCUBIC_FUZZ_TRACE") != nullptr;
};

inline bool finite(const Vec3<double>& v) noexcept {
  return rcubic::isfinite(v);
}
inline bool finite(const Mat3<double>& m) noexcept {
  return rcubic::isfinite(m);
}

/// The SO3 invariant at the precision the documentation promises for double: finite,
/// ||R^T R - I||_F <= tol and |det R - 1| <= tol.
inline void require_rotation(const Mat3<double>& r, double tol, const char* what) {
  require(finite(r), what);
  const double drift = SO3<double>::orthonormality_error(r);
  require(drift <= tol, what, drift);
  require(std::abs(r.determinant() - 1.0) <= tol, what, r.determinant());
}

}  // namespace rcubic::fuzz
