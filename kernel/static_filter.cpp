#include <regionmill/kernel/static_filter.h>

#if !defined(__SSE2__)
#include <cfenv>

namespace regionmill {

namespace {
constexpr int kWatched = FE_UNDERFLOW | FE_OVERFLOW | FE_INVALID | FE_DIVBYZERO;
}

// Portable path (non-SSE targets): the same contract through <cfenv>.
FpFlagGuard::FpFlagGuard() {
  saved_ = static_cast<unsigned>(std::fetestexcept(kWatched));
  std::feclearexcept(kWatched);
}
FpFlagGuard::~FpFlagGuard() {
  std::feclearexcept(kWatched);
  std::feraiseexcept(static_cast<int>(saved_));
}
bool FpFlagGuard::tripped() const {
  return std::fetestexcept(kWatched) != 0;
}

}  // namespace regionmill
#endif
