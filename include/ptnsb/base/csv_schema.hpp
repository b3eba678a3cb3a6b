#pragma once
/// The columns of trajectory.csv, shared by the writer (io/) and the reader the figures use
/// (render/), so the two cannot drift apart. docs/outputs.md describes each column.
#include <array>
#include <string>
#include <string_view>

namespace ptnsb::csv {

/// trajectory.csv, in order; one row per recorded step and agent.
inline constexpr std::array<std::string_view, 11> kTrajectoryColumns = {"t",
                                                                        "agent",
                                                                        "x",
                                                                        "y",
                                                                        "u_x",
                                                                        "u_y",
                                                                        "phat_x",
                                                                        "phat_y",
                                                                        "formation_error",
                                                                        "nearest_distance",
                                                                        "conflict"};

/// The header line of trajectory.csv, without the newline.
inline constexpr std::string_view kTrajectoryHeader =
    "t,agent,x,y,u_x,u_y,phat_x,phat_y,formation_error,nearest_distance,conflict";

/// The columns trajectory.csv has after those, only when some follower is a robot that turns
/// (docs/robots.md): x, y are then the controlled point q_i, and these the heading theta_i and
/// the body's axle point p_i (the leader's row: 0 and its x, y).
inline constexpr std::array<std::string_view, 3> kTrajectoryRobotColumns = {"heading", "body_x",
                                                                            "body_y"};
/// The header line of a trajectory.csv with robots that turn, without the newline.
inline constexpr std::string_view kTrajectoryRobotHeader =
    "t,agent,x,y,u_x,u_y,phat_x,phat_y,formation_error,nearest_distance,conflict,heading,body_x,"
    "body_y";

/// contacts.csv's header line, without the newline. agent_a and agent_b are agent numbers as in
/// trajectory.csv's `agent` (followers 1..N), and t is the same instant as there: t0 + step dt.
inline constexpr std::string_view kContactsHeader = "step,t,agent_a,agent_b,name_a,name_b,x,y";

/// followers.csv's header line, without the newline: one row per follower, agent numbers as in
/// trajectory.csv. time_to_target is empty when the follower ended outside the tolerance.
inline constexpr std::string_view kFollowersHeader =
    "agent,name,radius,start_x,start_y,offset_x,offset_y,time_to_target,final_formation_error,"
    "deadlock_events";

/// links.csv's header line, without the newline: one row per link of the network (a scene with a
/// `network:`), sender and receiver by name (the leader is L); ages and time in range in seconds.
inline constexpr std::string_view kLinksHeader =
    "sender,receiver,sent,delivered,dropped,mean_age,max_age,time_in_range";

/// received.csv's header line, without the newline: per step trajectory.csv records, one row per
/// link of the network in links.csv's order: the age (s) of the value the receiver holds from the
/// sender (now minus the step it was sent at).
inline constexpr std::string_view kReceivedHeader = "t,sender,receiver,age";

/// ways.csv's header line, without the newline: per step trajectory.csv records, one row per
/// corner still ahead of each follower that the way-finding layer steers along a way, in the
/// way's order (corner 0 is the one (7) steers towards now; the last is the way's end). A
/// follower steered by the paper's (7) has no rows.
inline constexpr std::string_view kWaysHeader = "t,agent,corner,x,y";

/// Appends `text` as one CSV field per RFC 4180: as it is, unless it holds a comma, a double
/// quote, CR or LF; then inside double quotes, each double quote doubled (`a,"b` -> `"a,""b"`).
/// Every CSV writer puts text fields (names) through here, so no name can shift a column.
inline void append_csv_field(std::string& out, std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) {
    out += text;
    return;
  }
  out += '"';
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

/// True if kTrajectoryHeader is kTrajectoryColumns joined by commas (checked at compile time).
constexpr bool trajectory_header_matches_columns() {
  std::size_t at = 0;
  for (std::size_t k = 0; k < kTrajectoryColumns.size(); ++k) {
    if (k > 0 && kTrajectoryHeader[at++] != ',') return false;
    if (kTrajectoryHeader.substr(at, kTrajectoryColumns[k].size()) != kTrajectoryColumns[k]) {
      return false;
    }
    at += kTrajectoryColumns[k].size();
  }
  return at == kTrajectoryHeader.size();
}
static_assert(trajectory_header_matches_columns());
static_assert(kTrajectoryRobotHeader.substr(0, kTrajectoryHeader.size()) == kTrajectoryHeader &&
              kTrajectoryRobotHeader.substr(kTrajectoryHeader.size()) == ",heading,body_x,body_y");

}  // namespace ptnsb::csv
