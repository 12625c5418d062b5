// Whether readers verify CRC-32s. The fuzzer build (tests/pack/run_fuzz.sh) skips the checks
// so that mutated inputs reach every size check and decoder behind them; everything else is
// the same code.
#pragma once

namespace cslf {

#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
inline constexpr bool kVerifyChecksums = false;
#else
inline constexpr bool kVerifyChecksums = true;
#endif

}  // namespace cslf
