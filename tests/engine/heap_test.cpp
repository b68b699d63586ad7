// core::HeapOnHugePages (engine/core/heap.h). Each case runs in a child process of its
// own, since the call changes the process's malloc for good; the one that grows the heap
// in a fresh one (this binary run again), since a heap the other tests have used may
// hold free blocks that serve the growth's allocation, as a command's new heap does not.
#include "engine/core/heap.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <string>

namespace twin::core {
namespace {

// the VmFlags line of the mapping that holds `address` (/proc/self/smaps), empty when none does
std::string VmFlagsAt(std::uintptr_t address) {
  std::ifstream smaps("/proc/self/smaps");
  bool inside = false;
  for (std::string line; std::getline(smaps, line);) {
    unsigned long lo = 0, hi = 0;
    if (std::sscanf(line.c_str(), "%lx-%lx ", &lo, &hi) == 2) inside = address >= lo && address < hi;
    if (inside && line.rfind("VmFlags:", 0) == 0) return line + " ";
  }
  return "";
}

// the start of the brk heap (the "[heap]" line of /proc/self/maps), 0 when there is none
std::uintptr_t HeapStart() {
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    unsigned long lo = 0, hi = 0;
    if (line.find("[heap]") != std::string::npos && std::sscanf(line.c_str(), "%lx-%lx ", &lo, &hi) == 2) return lo;
  }
  return 0;
}

// the exit code of `check` run in a child process: 0 when every expectation held, else
// the bit of the first that failed. With `fresh_test`, the child is this test binary run
// again for that test alone, where `check` starts with a heap of its own
int InChild(const std::function<int()>& check, const char* fresh_test = nullptr) {
  constexpr const char* kFresh = "TWIN_HEAP_TEST_FRESH";
  if (fresh_test && std::getenv(kFresh)) ::_exit(check());  // the fresh run itself
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!fresh_test) ::_exit(check());
    ::setenv(kFresh, "1", 1);
    const std::string filter = std::string("--gtest_filter=HeapOnHugePages.") + fresh_test;
    ::execl("/proc/self/exe", "/proc/self/exe", filter.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  if (pid < 0 || ::waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitizersAllocate = true;  // their allocators have no heap to advise
#else
constexpr bool kSanitizersAllocate = false;
#endif

TEST(HeapOnHugePages, AdvisesTheGrownHeapAndServesLargeBlocksFromIt) {
  const int failed = InChild(
      [] {
        ::unsetenv("GLIBC_TUNABLES");
        const HeapRange range = HeapOnHugePages();
        if (kSanitizersAllocate) return range.hi == range.lo ? 0 : 16;
        if (range.hi - range.lo < static_cast<std::uintptr_t>(kHugeHeap_MiB - 4) << 20) return 1;
        if (VmFlagsAt(range.lo).find(" hg ") == std::string::npos) return 2;
        // a frame-sized block comes from that heap, not from a mapping of its own. It may
        // start in the free top the heap had before it grew, below range.lo
        const auto top = reinterpret_cast<std::uintptr_t>(sbrk(0));
        char* block = static_cast<char*>(std::malloc(8 << 20));
        const auto at = reinterpret_cast<std::uintptr_t>(block);
        if (at < HeapStart() || at + (8 << 20) > top) return 4;
        for (size_t i = 0; i < (8u << 20); i += 4096) block[i] = 1;
        std::free(block);
        // and what is freed stays for the next blocks
        if (reinterpret_cast<std::uintptr_t>(sbrk(0)) != top) return 8;
        return 0;
      },
      "AdvisesTheGrownHeapAndServesLargeBlocksFromIt");
  EXPECT_EQ(failed, 0);
}

TEST(HeapOnHugePages, LeavesTheHeapToGlibcsOwnTunable) {
  const int failed = InChild([] {
    ::setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=0", 1);
    const auto top = reinterpret_cast<std::uintptr_t>(sbrk(0));
    const HeapRange range = HeapOnHugePages();
    if (range.hi != range.lo) return 1;
    if (reinterpret_cast<std::uintptr_t>(sbrk(0)) != top) return 2;  // not grown
    return 0;
  });
  EXPECT_EQ(failed, 0);
}

}  // namespace
}  // namespace twin::core
