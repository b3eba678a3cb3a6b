// Box2D's step timers, defined here so that they cost nothing.
//
// b2World::Step fills a b2Profile (the times of its phases) at every step and island with
// b2Timer, whose constructor, Reset() and GetMilliseconds() each call gettimeofday: about 30 % of
// a 4-follower world's step (docs/benchmarks.md, "Many worlds in one process"). Box2D 2.4.1 as
// Debian packages it (libbox2d.so) has no switch for them, and ptnsb never reads the profile
// (nothing calls b2World::GetProfile, and the profile decides nothing in Box2D's own step).
//
// libbox2d.so calls these three members through its PLT (they are exported, default visibility,
// and the library is not linked -Bsymbolic), so the dynamic linker binds its calls to the first
// definition in the lookup order. A program that links ptnsb's plant layer statically (ptnsb, the
// test programs) defines them itself, before any shared library, and the linker exports them
// because libbox2d.so names them. The Python module (_core, opened by dlopen) defines and exports
// them too, and comes before its own dependency libbox2d.so in the scope its libraries are bound
// in. Box2D's b2Profile then reads 0 in every one of them (tests/batch_test.cpp,
// Box2DTimers.*, and the ctest box2d_timers that reads the programs' dynamic symbols). A program
// of its own that links the plant layer (FormationPlugin) and reads GetProfile() reads 0 too.
//
// The layout is the packaged header's (b2_timer.h: two unsigned long long on Linux), which
// libbox2d.so's inline code does not touch: only these members read or write them.
#include "plant/box2d_timer.hpp"

#include <box2d/b2_timer.h>

static_assert(sizeof(b2Timer) == 2 * sizeof(unsigned long long),
              "b2Timer's layout is not the packaged Box2D 2.4.1's (b2_timer.h, Linux)");

b2Timer::b2Timer() : m_start_sec(0), m_start_usec(0) {}

void b2Timer::Reset() {}

float b2Timer::GetMilliseconds() const {
  return 0.0f;
}

namespace ptnsb {

bool box2d_timers_read_zero() {
  return true;
}

}  // namespace ptnsb
