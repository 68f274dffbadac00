// Foundation: status table, fixed-capacity vector, and the heap trap itself (it must be able to fail).
#include <pavise/pavise.hpp>

#include "alloc_trap.hpp"

#include <gtest/gtest.h>
#include <Eigen/Core>

#include <cstdlib>
#include <cstring>
#include <new>

namespace {

using pavise::Status;

constexpr Status kAllStatuses[] = {Status::kOk,
                                   Status::kInvalidInput,
                                   Status::kInvalidSurface,
                                   Status::kTableMismatch,
                                   Status::kMissesSphere,
                                   Status::kOutsideCap,
                                   Status::kStartsInside,
                                   Status::kUnreachable,
                                   Status::kOutsideJointLimits,
                                   Status::kDegenerate,
                                   Status::kNotCovered,
                                   Status::kInCollision,
                                   Status::kLate,
                                   Status::kBudgetExhausted,
                                   Status::kCapacityExceeded,
                                   Status::kNotReady,
                                   Status::kTableCorrupt,
                                   Status::kNoSafeMotion,
                                   Status::kLeftArmUnavailable,
                                   Status::kRejectedByGate,
                                   Status::kOutOfOrder,
                                   Status::kNoTrack,
                                   Status::kTrackLost,
                                   Status::kGrazing};

TEST(Status, EveryStatusHasADistinctNameAndMessage) {
  for (Status a : kAllStatuses) {
    EXPECT_STRNE(pavise::to_string(a), "unknown status");
    EXPECT_STRNE(pavise::status_name(a), "unknown");
    for (Status b : kAllStatuses) {
      if (a == b) continue;
      EXPECT_STRNE(pavise::status_name(a), pavise::status_name(b));
    }
  }
}

TEST(Status, UnknownValueGetsSentinel) {
  EXPECT_STREQ(pavise::to_string(static_cast<Status>(250)), "unknown status");
  EXPECT_STREQ(pavise::status_name(static_cast<Status>(250)), "unknown");
}

TEST(Status, MisuseGroup) {
  EXPECT_TRUE(pavise::is_misuse(Status::kInvalidInput));
  EXPECT_FALSE(pavise::is_misuse(Status::kOk));
  EXPECT_FALSE(pavise::is_misuse(Status::kMissesSphere));
}

TEST(FixedVector, RefusesToGrowPastCapacity) {
  pavise::FixedVector<int, 3> v;
  {
    pavise_test::NoHeapScope no_heap;
    EXPECT_TRUE(v.push_back(1));
    EXPECT_TRUE(v.push_back(2));
    EXPECT_TRUE(v.push_back(3));
    EXPECT_FALSE(v.push_back(4));
  }
  EXPECT_EQ(v.size(), 3u);
  EXPECT_TRUE(v.full());
  EXPECT_EQ(v.back(), 3);
  v.truncate(5);
  EXPECT_EQ(v.size(), 3u);
  v.truncate(1);
  EXPECT_EQ(v.size(), 1u);
  v.pop_back();
  v.pop_back();
  EXPECT_TRUE(v.empty());
}

// The trap must actually fire, or every "no heap" assertion elsewhere would be vacuous.
TEST(AllocTrapDeathTest, OperatorNewAborts) {
  EXPECT_DEATH(
      {
        pavise_test::NoHeapScope no_heap;
        int* volatile p = new int(1);  // volatile: the compiler may not elide the allocation
        delete p;
      },
      "heap allocation inside NoHeapScope");
}

TEST(AllocTrapDeathTest, MallocAborts) {
  EXPECT_DEATH(
      {
        pavise_test::NoHeapScope no_heap;
        void* volatile p = std::malloc(16);
        std::free(p);
      },
      "heap allocation inside NoHeapScope");
}

using DynamicVector = Eigen::Matrix<double, Eigen::Dynamic, 1>;

TEST(AllocTrapDeathTest, DynamicEigenAborts) {
  EXPECT_DEATH(
      {
        pavise_test::NoHeapScope no_heap;
        DynamicVector v(32);
        v.setZero();
      },
      "");
}

TEST(AllocTrap, CountsAllocationsOutsideScope) {
  const std::size_t before = pavise_test::allocation_count();
  int* volatile p = new int(2);
  delete p;
  EXPECT_GT(pavise_test::allocation_count(), before);
}

}  // namespace
