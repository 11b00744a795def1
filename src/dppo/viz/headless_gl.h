// An OpenGL context without a display (EGL on Mesa's surfaceless platform: software rendering
// where there is no GPU), current on the constructing thread for the object's life.
#pragma once

#include <memory>

namespace dppo::viz {

class HeadlessGl {
 public:
  HeadlessGl();  // throws std::runtime_error saying what is missing
  ~HeadlessGl();
  HeadlessGl(const HeadlessGl&) = delete;
  HeadlessGl& operator=(const HeadlessGl&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dppo::viz
