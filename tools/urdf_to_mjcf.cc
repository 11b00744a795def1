// Writes dppo's model file of the quadruped from its URDF
// (src/dppo/tasks/locomotion/urdf_import.h):
//   build/urdf_to_mjcf assets/robots/anymal_c/anymal_c.urdf src/dppo/tasks/locomotion/anymal_c.xml
// A test (Robot.ModelFileIsTheUrdfs) fails when the committed file differs from what this writes.
#include <fstream>
#include <iostream>
#include <sstream>

#include "dppo/tasks/locomotion/urdf_import.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: urdf_to_mjcf ROBOT.urdf OUT.xml\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  std::stringstream urdf;
  if (!(urdf << in.rdbuf())) {
    std::cerr << argv[1] << ": cannot read the URDF\n";
    return 1;
  }
  try {
    const std::string xml = dppo::mjcf_from_urdf(urdf.str());
    std::ofstream out(argv[2], std::ios::binary);
    if (!(out << xml)) throw std::runtime_error(std::string(argv[2]) + ": cannot write");
  } catch (const std::exception& e) {
    std::cerr << argv[1] << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}
