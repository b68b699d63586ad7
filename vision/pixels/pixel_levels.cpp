// Which build of the per-pixel loops runs (pixel_loops.h).
#include <stdexcept>
#include <string>

#include "vision/pixels/pixel_loops.h"

namespace twin::vision::pixels {

namespace baseline {
extern const Table kTable;
}
#ifdef TWIN_PIXEL_WIDE_LEVELS
namespace x86_64_v3 {
extern const Table kTable;
}
namespace x86_64_v4 {
extern const Table kTable;
}
#endif

const char* Name(Level level) {
  switch (level) {
    case Level::kBaseline: return "baseline";
    case Level::kX86_64_V3: return "x86-64-v3";
    case Level::kX86_64_V4: return "x86-64-v4";
  }
  return "?";
}

bool Runs(Level level) {
  if (level == Level::kBaseline) return true;
#ifdef TWIN_PIXEL_WIDE_LEVELS
  // libgcc's check covers the instructions and the operating system's saving of the
  // wider registers
  __builtin_cpu_init();
  if (level == Level::kX86_64_V3) return __builtin_cpu_supports("x86-64-v3");
  if (level == Level::kX86_64_V4) return __builtin_cpu_supports("x86-64-v4");
#endif
  return false;
}

const Table& LoopsOf(Level level) {
  if (!Runs(level)) throw std::invalid_argument(std::string("this CPU does not run the pixel loops of ") + Name(level));
  switch (level) {
#ifdef TWIN_PIXEL_WIDE_LEVELS
    case Level::kX86_64_V3: return x86_64_v3::kTable;
    case Level::kX86_64_V4: return x86_64_v4::kTable;
#endif
    default: return baseline::kTable;
  }
}

Level Widest() {
  static const Level widest = [] {
    Level w = Level::kBaseline;
    for (Level l : kLevels)
      if (Runs(l)) w = l;
    return w;
  }();
  return widest;
}

const Table& Loops() {
  static const Table& loops = LoopsOf(Widest());
  return loops;
}

}  // namespace twin::vision::pixels
