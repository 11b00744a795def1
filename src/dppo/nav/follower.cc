#include "dppo/nav/follower.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dppo {

WaypointFollower::WaypointFollower(const Route& route, const Point2& start, FollowerConfig config)
    : config_(config) {
  points_.push_back(start);
  begins_.push_back(0.0);
  for (const auto& segment : route.segments) {
    points_.push_back(segment.to);
    speeds_.push_back(segment.speed);
  }
  for (double end : route.segment_ends(start)) begins_.push_back(end);  // the last: the end
}

Point2 WaypointFollower::point_along(double s) const {
  const int last = static_cast<int>(speeds_.size()) - 1;
  int k = 0;
  while (k < last && s > begins_[k + 1]) ++k;
  const Point2 &a = points_[k], &b = points_[k + 1];
  const double length = begins_[k + 1] - begins_[k];
  const double t = std::clamp((s - begins_[k]) / length, 0.0, 1.0);
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
}

NavCommand WaypointFollower::command(const Pose2& pose) {
  const int last = static_cast<int>(speeds_.size()) - 1;
  const Point2& goal = points_.back();
  if (done_ || std::hypot(goal.x - pose.x, goal.y - pose.y) < config_.reach) {
    done_ = true;
    segment_ = last;
    return {};
  }
  double along = 0;  // of the projection on the current segment, m from its start
  for (;;) {
    const Point2 &a = points_[segment_], &b = points_[segment_ + 1];
    const double length = begins_[segment_ + 1] - begins_[segment_];
    along = ((pose.x - a.x) * (b.x - a.x) + (pose.y - a.y) * (b.y - a.y)) / length;
    const bool reached = along >= length || std::hypot(b.x - pose.x, b.y - pose.y) < config_.reach;
    if (!reached || segment_ == last) break;
    ++segment_;
  }
  const double s = begins_[segment_] + std::max(0.0, along);
  progress_ = std::max(progress_, std::min(s, begins_.back()));
  const Point2 target = point_along(s + config_.lookahead);
  const double error = std::remainder(std::atan2(target.y - pose.y, target.x - pose.x) - pose.yaw,
                                      2 * std::numbers::pi);
  NavCommand c;
  c.yaw_rate = std::clamp(config_.yaw_gain * error, -config_.max_yaw_rate, config_.max_yaw_rate);
  c.vx = speeds_[segment_] * std::max(0.0, std::cos(error));
  return c;
}

}  // namespace dppo
