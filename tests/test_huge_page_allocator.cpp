// The allocator behind the engine's large arrays: ordinary memory for small ones, whole
// advised 2 MiB pages for large ones, and the same contents either way.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/huge_page_allocator.hpp"

namespace {

using riser::LargeVector;
namespace huge_pages = riser::huge_pages;

struct alignas(64) Record {
  double values[8];
};

std::uintptr_t address(const void* p) { return reinterpret_cast<std::uintptr_t>(p); }

// The kernel's transparent huge page mode ("always", "madvise" or "never"), or "" where
// there is none.
std::string huge_page_mode() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  std::getline(in, line);
  const auto open = line.find('['), close = line.find(']');
  return open == std::string::npos || close == std::string::npos
             ? ""
             : line.substr(open + 1, close - open - 1);
}

// Whether the kernel counts the mapping that holds p as eligible for huge pages
// (/proc/self/smaps, "THPeligible"), or -1 if it does not say.
int eligible_for_huge_pages(const void* p) {
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t begin = 0, end = 0;
    char dash = 0;
    std::istringstream range(line);
    if (range >> std::hex >> begin >> dash >> end && dash == '-' &&
        line.find(':') > line.find(' ')) {
      inside = address(p) >= begin && address(p) < end;
      continue;
    }
    if (inside && line.rfind("THPeligible:", 0) == 0) return std::stoi(line.substr(12));
  }
  return -1;
}

TEST(HugePageAllocator, SmallArraysKeepTheirTypesAlignment) {
  LargeVector<Record> small(4);
  EXPECT_EQ(address(small.data()) % alignof(Record), 0u);
  EXPECT_FALSE(huge_pages::worth_it(small.size() * sizeof(Record)));
}

TEST(HugePageAllocator, LargeArraysStartOnAHugePage) {
  const std::size_t n = huge_pages::kSmallestBytes / sizeof(int);
  LargeVector<int> large(n, 7);
  ASSERT_TRUE(huge_pages::worth_it(n * sizeof(int)));
  EXPECT_EQ(address(large.data()) % huge_pages::kPageBytes, 0u);
  EXPECT_EQ(large.front(), 7);
  EXPECT_EQ(large.back(), 7);
}

TEST(HugePageAllocator, GrowingAcrossTheThresholdKeepsTheContents) {
  LargeVector<std::int64_t> v;
  for (std::int64_t k = 0; k < 300000; ++k) v.push_back(3 * k + 1);  // 2.4 MB, several moves
  ASSERT_EQ(v.size(), 300000u);
  for (std::int64_t k = 0; k < 300000; k += 997)
    ASSERT_EQ(v[static_cast<std::size_t>(k)], 3 * k + 1);
  LargeVector<std::int64_t> copy = v;
  EXPECT_EQ(copy, v);
  v.clear();
  v.shrink_to_fit();
  EXPECT_TRUE(v.empty());
}

TEST(HugePageAllocator, TheKernelMayBackLargeArraysWithHugePages) {
  const std::string mode = huge_page_mode();
  if (mode != "always" && mode != "madvise")
    GTEST_SKIP() << "no transparent huge pages on request here";
  LargeVector<Record> records(huge_pages::kPageBytes / sizeof(Record));
  const int eligible = eligible_for_huge_pages(records.data());
  if (eligible < 0) GTEST_SKIP() << "the kernel does not report THPeligible";
  EXPECT_EQ(eligible, 1) << "a large array was not advised for huge pages (mode " << mode << ")";
}

}  // namespace
