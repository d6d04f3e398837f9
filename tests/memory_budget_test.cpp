// The memory budget (core/memory_budget.h): half the machine's memory or SENCA_MEMORY_BUDGET_MIB,
// and the one message every check over it gives.
#include "core/memory_budget.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>

namespace senca {
namespace {

TEST(MemoryBudget, HalfThePhysicalMemoryUnlessTheEnvironmentSaysOtherwise) {
    unsetenv("SENCA_MEMORY_BUDGET_MIB");
    EXPECT_EQ(memory_budget(), int64_t(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGESIZE) / 2);
    setenv("SENCA_MEMORY_BUDGET_MIB", "300", 1);
    EXPECT_EQ(memory_budget(), int64_t(300) << 20);
    // Not a positive whole number of MiB: ignored.
    for (const char* bad : {"0", "-5", "12x", "1.5", ""}) {
        setenv("SENCA_MEMORY_BUDGET_MIB", bad, 1);
        EXPECT_EQ(memory_budget(), int64_t(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGESIZE) / 2) << bad;
    }
    unsetenv("SENCA_MEMORY_BUDGET_MIB");
}

TEST(MemoryBudget, BytesAreShownRoundedUp) {
    EXPECT_EQ(bytes_text(512), "512 bytes");
    EXPECT_EQ(bytes_text(1024), "1.0 KiB");
    EXPECT_EQ(bytes_text(1025), "1.1 KiB");
    EXPECT_EQ(bytes_text(int64_t(3) << 30), "3.0 GiB");
    EXPECT_EQ(bytes_text((int64_t(100) << 20) + 1), "101 MiB");
}

TEST(MemoryBudget, OverTheBudgetSaysHowMuchAndWhatToLower) {
    setenv("SENCA_MEMORY_BUDGET_MIB", "64", 1);
    EXPECT_FALSE(over_memory_budget(int64_t(64) << 20, "x", "y"));
    EXPECT_EQ(*over_memory_budget((int64_t(64) << 20) + 1, "the thing", "lower its size"),
              "the thing would take 65 MiB of memory, over the budget of 64 MiB (SENCA_MEMORY_BUDGET_MIB); lower its size");
    unsetenv("SENCA_MEMORY_BUDGET_MIB");
    const auto message = over_memory_budget(memory_budget() + 1, "the thing", "lower its size");
    ASSERT_TRUE(message);
    EXPECT_NE(message->find("(half of this machine's memory); lower its size"), std::string::npos) << *message;
}

}  // namespace
}  // namespace senca
