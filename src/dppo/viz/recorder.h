// `dppo record`: a play session rendered headless, frame by frame, to a video or PNG sequence,
// following a timeline of commands and beta changes.
#pragma once

#include <string>
#include <vector>

#include "dppo/play/play_session.h"

namespace dppo::viz {

struct RecordOptions {
  ViewOptions view;
  std::string timeline;  // file; empty: stand still at the initial betas for `duration`
  double duration = 0;   // s, used without a timeline
  std::string out;       // video file (.mp4, ...) or directory ending in '/' for PNGs
  int fps = 25;
};

// Records; returns the number of frames written.
int record(const RecordOptions& options);

}  // namespace dppo::viz
