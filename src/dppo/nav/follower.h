// The waypoint follower: turns a route into the command the locomotion policy was trained on
// (forward speed, yaw rate; no sideways speed), a pure-pursuit controller:
// - the target is the point `lookahead` m further along the route than the base's projection on
//   its current segment (it may lie on the next segment, which rounds the corners);
// - yaw rate = clamp(yaw_gain * heading error to the target, +-max_yaw_rate) (training's
//   heading command: clamp(0.5 * error, +-1 rad/s));
// - forward speed = the segment's speed x max(0, cos(heading error)): full speed when aligned,
//   turning on the spot beyond 90 degrees;
// - a segment is done once the projection reaches its end or the base is within `reach` m of its
//   waypoint; the route once the base is within `reach` of the last waypoint (the command then 0).
#pragma once

#include <vector>

#include "dppo/nav/route.h"

namespace dppo {

struct FollowerConfig {
  double lookahead = 0.8;     // m
  double yaw_gain = 1.0;      // rad/s per rad of heading error
  double max_yaw_rate = 1.0;  // rad/s (training's commands reach 1 rad/s)
  double reach = 0.4;         // m
};

struct Pose2 {
  double x = 0, y = 0, yaw = 0;
};

struct NavCommand {
  double vx = 0, vy = 0, yaw_rate = 0;
};

class WaypointFollower {
 public:
  WaypointFollower(const Route& route, const Point2& start, FollowerConfig config = {});

  // The command for the base at `pose`; advances the segment.
  NavCommand command(const Pose2& pose);
  int segment() const { return segment_; }  // the one being followed (the last once done)
  bool done() const { return done_; }
  // m along the route of the base's projection (monotone: the furthest reached)
  double progress() const { return progress_; }

 private:
  Point2 point_along(double s) const;  // the route's point s m from its start

  std::vector<Point2> points_;  // start, then every waypoint
  std::vector<double> speeds_;  // per segment
  std::vector<double> begins_;  // m along the route where each segment starts
  FollowerConfig config_;
  int segment_ = 0;
  bool done_ = false;
  double progress_ = 0;
};

}  // namespace dppo
