#pragma once
// Box2D's step timers, replaced by ptnsb's (box2d_timer.cpp).

namespace ptnsb {

// True: b2Timer is ptnsb's, whose time always reads 0. Box2DPlant's constructor calls it so that
// a static link takes box2d_timer.cpp's object along with the plant's, whatever the link order
// and with or without the unity build (an object of an archive is linked only when something
// names one of its symbols, and nothing but libbox2d.so names b2Timer's).
bool box2d_timers_read_zero();

}  // namespace ptnsb
