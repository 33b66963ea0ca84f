// The progress line's ETA (src/run/progress.cpp): from this process's own pace, so that a run
// resumed at t = 50 s of 100 s does not promise to finish in the time it has run so far.
#include <gtest/gtest.h>

#include "run/progress.hpp"

namespace gridsph {
namespace {

TEST(Progress, EtaOfAFreshRunIsItsPaceTimesWhatIsLeft) {
  // 10 s of wall time for the first 20 s of 100 s: 40 s more.
  EXPECT_DOUBLE_EQ(eta_seconds(10, 20, 0, 100), 40);
}

TEST(Progress, EtaOfAResumedRunCountsOnlyItsOwnPart) {
  // Resumed at t = 50 s, 10 s of wall time to reach t = 55 s: the 45 s left take 90 s, not the
  // 10 s that t / t_end = 0.55 done in 10 s would suggest.
  EXPECT_DOUBLE_EQ(eta_seconds(10, 55, 50, 100), 90);
}

TEST(Progress, EtaAtTheEndIsZeroAndBeforeAnyProgressUnknown) {
  EXPECT_EQ(eta_seconds(10, 100, 0, 100), 0);
  EXPECT_EQ(eta_seconds(10, 100.5, 50, 100), 0);
  EXPECT_LT(eta_seconds(10, 50, 50, 100), 0);
}

}  // namespace
}  // namespace gridsph
