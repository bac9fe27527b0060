#pragma once
// Shared test helpers: an Eigen matcher with an absolute tolerance and a
// readable failure message.
#include <gmock/gmock.h>

#include <Eigen/Core>
#include <sstream>

namespace geoloc::test {

// EXPECT_THAT(actual, IsNear(expected, 1e-9)): every coefficient within tol.
MATCHER_P2(IsNear, expected, tol, "") {
  if (arg.rows() != expected.rows() || arg.cols() != expected.cols()) {
    *result_listener << "size " << arg.rows() << "x" << arg.cols() << " vs " << expected.rows()
                     << "x" << expected.cols();
    return false;
  }
  const double err = (arg - expected).cwiseAbs().maxCoeff();
  if (err > tol) {
    Eigen::IOFormat fmt(10, 0, ", ", "; ", "", "", "[", "]");
    *result_listener << "max |diff| " << err << " > " << tol << "\n actual:   " << arg.format(fmt)
                     << "\n expected: " << expected.format(fmt);
    return false;
  }
  return true;
}

}  // namespace geoloc::test
