#pragma once
// CVODE options for a reference solution in tests: rtol 1e-13, atol 1e-16 (about as tight
// as double allows for these problems) and room for the steps that takes.

#include <rcubic/cvode.hpp>

namespace rcubic::test {

inline CvodeOptions reference_cvode_options() {
  CvodeOptions o;
  o.rtol = 1e-13;
  o.atol = 1e-16;
  o.max_steps_between_outputs = 1000000;
  return o;
}

}  // namespace rcubic::test
