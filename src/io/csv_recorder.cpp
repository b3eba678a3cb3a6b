#include "ptnsb/io/csv_recorder.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "ptnsb/base/atomic_file.hpp"
#include "ptnsb/base/csv_schema.hpp"
#include "ptnsb/base/number_format.hpp"
#include "ptnsb/base/output_directory.hpp"

namespace ptnsb {

namespace {

// A link's end as links.csv and received.csv name it: the leader is L, a follower its name.
std::string_view link_end_name(const Model& model, int agent) {
  return agent == kLeader ? std::string_view("L") : std::string_view(model.followers[agent].name);
}

}  // namespace

SampledCsvRecorder::SampledCsvRecorder(const std::filesystem::path& path, long every,
                                       std::string_view header)
    : path_(path), every_(std::max(1L, every)) {
  // A symbolic link planted in a run folder from someone else is replaced, never followed
  // (base/output_directory.hpp); the descriptor is not inherited by ffmpeg or gnuplot.
  file_ = ::fdopen(create_fresh_file(path), "wb");
  if (file_ == nullptr) {
    throw std::runtime_error("cannot create " + path.string() + ": " + std::strerror(errno));
  }
  const std::string first_line = std::string(header) + "\n";
  if (std::fputs(first_line.c_str(), file_) < 0) {
    error_ = "cannot write " + path.string() + ": " + std::strerror(errno);
  }
}

SampledCsvRecorder::~SampledCsvRecorder() {
  if (file_ != nullptr) std::fclose(file_);
}

void SampledCsvRecorder::write(const Snapshot& s) {
  line_.clear();
  format(s, line_);
  // One fwrite per step: a run stopped between steps leaves only whole lines.
  if (std::fwrite(line_.data(), 1, line_.size(), file_) != line_.size()) {
    error_ = "cannot write " + path_.string() + ": " + std::strerror(errno);
  }
  last_written_ = s.state.step;
}

std::string SampledCsvRecorder::on_step(const Snapshot& s) {
  if (!error_.empty()) return error_;
  const bool last = s.state.step == s.model.step_count();
  if (s.state.step % every_ == 0 || last) write(s);
  return error_;
}

void SampledCsvRecorder::on_end(const Snapshot& final_snapshot, const RunEnd& /*end*/) {
  if (file_ == nullptr) return;
  if (error_.empty() && last_written_ != final_snapshot.state.step) write(final_snapshot);
  if (std::fclose(file_) != 0 && error_.empty()) {
    error_ = "cannot close " + path_.string() + ": " + std::strerror(errno);
  }
  file_ = nullptr;
}

TrajectoryRecorder::TrajectoryRecorder(const std::filesystem::path& path, long every,
                                       bool robot_columns)
    : SampledCsvRecorder(path, every,
                         robot_columns ? csv::kTrajectoryRobotHeader : csv::kTrajectoryHeader),
      robot_columns_(robot_columns) {}

void TrajectoryRecorder::format(const Snapshot& s, std::string& line) {
  const Model& model = s.model;
  const State& state = s.state;
  auto row = [&](int agent, const Vec2& p, const Vec2& u, const Vec2& phat, double error,
                 double nearest, bool conflict, double heading, const Vec2& body) {
    append_number(line, state.time);
    line += ',';
    line += std::to_string(agent);
    // Followers' positions are Box2D's float32 values: their shortest decimal is the float's.
    // The leader's are integrated in double, and some of those happen to be exact floats
    // (1.5118115093137874e-15): they keep the double's decimal.
    for (double v : {p.x(), p.y()}) {
      line += ',';
      if (agent == 0) {
        append_number(line, v);
      } else {
        append_number_or_float(line, v);
      }
    }
    for (double v : {u.x(), u.y(), phat.x(), phat.y(), error, nearest}) {
      line += ',';
      append_number(line, v);
    }
    line += conflict ? ",1" : ",0";
    if (robot_columns_) {
      // The heading and the axle point are Box2D's float32 values for a follower.
      for (double v : {heading, body.x(), body.y()}) {
        line += ',';
        if (agent == 0) {
          append_number(line, v);
        } else {
          append_number_or_float(line, v);
        }
      }
    }
    line += '\n';
  };
  double leader_nearest = kInfinity;
  for (const Vec2& p : state.position) {
    leader_nearest = std::min(leader_nearest, (p - state.leader_position).norm());
  }
  row(0, state.leader_position, s.leader_input, state.leader_position, 0.0, leader_nearest, false,
      0.0, state.leader_position);
  for (int i = 0; i < model.follower_count(); ++i) {
    const FollowerCommand& c = s.commands[i];
    row(i + 1, state.position[i], c.input, state.estimate[i], formation_error(model, state, i),
        c.nearest_distance, c.conflict, robot_columns_ ? state.heading[i] : 0.0,
        robot_columns_ ? body_position(model, state, i) : state.position[i]);
  }
}

ReceivedRecorder::ReceivedRecorder(const std::filesystem::path& path, long every)
    : SampledCsvRecorder(path, every, csv::kReceivedHeader) {}

void ReceivedRecorder::format(const Snapshot& s, std::string& line) {
  const Model& model = s.model;
  const State& state = s.state;
  const std::vector<NetworkLink>& links = model.network.links;
  for (std::size_t l = 0; l < links.size() && l < state.heard_sent_step.size(); ++l) {
    append_number(line, state.time);
    line += ',';
    csv::append_csv_field(line, link_end_name(model, links[l].sender));
    line += ',';
    csv::append_csv_field(line, link_end_name(model, links[l].receiver));
    line += ',';
    append_number(line, static_cast<double>(state.step - state.heard_sent_step[l]) * model.dt);
    line += '\n';
  }
}

WaysRecorder::WaysRecorder(const std::filesystem::path& path, long every)
    : SampledCsvRecorder(path, every, csv::kWaysHeader) {}

void WaysRecorder::format(const Snapshot& s, std::string& line) {
  for (std::size_t i = 0; i < s.commands.size(); ++i) {
    const std::span<const Vec2> corners = way_ahead(s, i);
    for (std::size_t k = 0; k < corners.size(); ++k) {
      append_number(line, s.state.time);
      line += ',';
      line += std::to_string(i + 1);
      line += ',';
      line += std::to_string(k);
      for (double v : {corners[k].x(), corners[k].y()}) {
        line += ',';
        append_number(line, v);
      }
      line += '\n';
    }
  }
}

void ContactsRecorder::on_end(const Snapshot& final_snapshot, const RunEnd& /*end*/) {
  try {
    write_contacts_csv(path_, final_snapshot.model, final_snapshot.contacts);
  } catch (const std::exception& e) {
    error_ = e.what();
  }
}

void write_contacts_csv(const std::filesystem::path& path, const Model& model,
                        std::span<const ContactEvent> contacts) {
  std::string out = std::string(csv::kContactsHeader) + "\n";
  for (const ContactEvent& c : contacts) {
    out += std::to_string(c.step) + ',';
    append_number(out, c.time);
    // A follower-obstacle contact names the obstacle as `obstacle:k` (Model::obstacles[k]) in
    // both of the second body's columns.
    const std::string other = c.with_obstacle() ? "obstacle:" + std::to_string(c.obstacle) : "";
    out += ',' + std::to_string(c.a + 1) + ',' +
           (c.with_obstacle() ? other : std::to_string(c.b + 1)) + ',';
    csv::append_csv_field(out, model.followers[c.a].name);
    out += ',';
    csv::append_csv_field(out, c.with_obstacle() ? other : model.followers[c.b].name);
    out += ',';
    append_number_or_float(out, c.point.x());  // Box2D's float32 contact point
    out += ',';
    append_number_or_float(out, c.point.y());
    out += '\n';
  }
  write_file_atomically(path, out);
}

void write_followers_csv(const std::filesystem::path& path, const Model& model,
                         const RunMetrics& metrics) {
  std::string out = std::string(csv::kFollowersHeader) + "\n";
  out.reserve(out.size() + static_cast<std::size_t>(model.follower_count()) * 128);
  for (int i = 0; i < model.follower_count(); ++i) {
    const Follower& f = model.followers[i];
    const RunMetrics::FollowerOutcome outcome =
        static_cast<std::size_t>(i) < metrics.follower_outcomes.size()
            ? metrics.follower_outcomes[i]
            : RunMetrics::FollowerOutcome{};
    out += std::to_string(i + 1);
    out += ',';
    csv::append_csv_field(out, f.name);
    for (double v : {f.radius, f.start.x(), f.start.y(), f.offset.x(), f.offset.y()}) {
      out += ',';
      append_number(out, v);
    }
    out += ',';
    if (outcome.time_to_target) append_number(out, *outcome.time_to_target);
    out += ',';
    append_number(out, outcome.final_formation_error);
    out += ',' + std::to_string(outcome.deadlock_events) + '\n';
  }
  write_file_atomically(path, out);
}

void write_links_csv(const std::filesystem::path& path, const Model& model,
                     std::span<const LinkCounters> links, long steps) {
  std::string out = std::string(csv::kLinksHeader) + "\n";
  const double dt = model.dt;
  for (std::size_t l = 0; l < links.size() && l < model.network.links.size(); ++l) {
    const NetworkLink& link = model.network.links[l];
    const LinkCounters& c = links[l];
    csv::append_csv_field(out, link_end_name(model, link.sender));
    out += ',';
    csv::append_csv_field(out, link_end_name(model, link.receiver));
    out += ',' + std::to_string(c.sent) + ',' + std::to_string(c.delivered) + ',' +
           std::to_string(c.dropped) + ',';
    append_number(out, steps > 0
                           ? static_cast<double>(c.age_sum_steps) / static_cast<double>(steps) * dt
                           : 0.0);
    out += ',';
    append_number(out, static_cast<double>(c.max_age_steps) * dt);
    out += ',';
    append_number(out, static_cast<double>(c.steps_in_range) * dt);
    out += '\n';
  }
  write_file_atomically(path, out);
}

}  // namespace ptnsb
