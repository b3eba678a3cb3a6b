#include "ptnsb/plant/contact_listener.hpp"

#include <box2d/b2_body.h>
#include <box2d/b2_contact.h>
#include <box2d/b2_fixture.h>

#include <algorithm>

namespace ptnsb {

ContactListener::ContactListener(const std::vector<b2Body*>& followers,
                                 const std::vector<std::pair<b2Fixture*, int>>& obstacles) {
  index_.reserve(followers.size());
  for (std::size_t i = 0; i < followers.size(); ++i) index_[followers[i]] = static_cast<int>(i);
  obstacle_index_.reserve(obstacles.size());
  for (const auto& [fixture, k] : obstacles) obstacle_index_[fixture] = k;
}

int ContactListener::index_of(const b2Body* body) const {
  const auto found = index_.find(body);
  return found == index_.end() ? -1 : found->second;
}

void ContactListener::BeginContact(b2Contact* contact) {
  if (!contact->IsTouching()) return;
  const b2Body* body_a = contact->GetFixtureA()->GetBody();
  const b2Body* body_b = contact->GetFixtureB()->GetBody();
  int a = index_of(body_a);
  int b = index_of(body_b);
  int obstacle = -1;
  if (a < 0 || b < 0) {
    // A follower and an obstacle (a polygon of many pieces touches once per piece: each counts).
    const int follower = a >= 0 ? a : b;
    const auto found =
        obstacle_index_.find(a >= 0 ? contact->GetFixtureB() : contact->GetFixtureA());
    if (follower < 0 || found == obstacle_index_.end()) return;
    a = follower;
    b = -1;
    obstacle = found->second;
  } else if (a > b) {
    std::swap(a, b);
  }
  b2WorldManifold manifold;
  contact->GetWorldManifold(&manifold);
  const b2Vec2 point = contact->GetManifold()->pointCount > 0
                           ? manifold.points[0]
                           : contact->GetFixtureA()->GetBody()->GetPosition();
  ContactEvent event{step_, time_, a, b, obstacle, Vec2(point.x, point.y)};
  events_.push_back(event);
}

}  // namespace ptnsb
