// The bench's image processing with OpenCV (Section VII-A): the cart position from its
// image position through the camera calibration, the pendulum angle from edges and the
// Hough transform.
//
// Everything it knows of the camera is a Calibration (calibration.h): the true camera
// (`ideal`, idealized) or what `twin calibrate` measured. Image points are undistorted
// and intersected with the calibrated rail plane before any geometry is done.
//
//   cart   mean of a band of rows across the cart body, divided by its closing wider
//          than the cart (what surrounds the cart, with the light's fall-off and the
//          vignetting) → the widest dark run; its two edges
//          located to sub-pixel by interpolating the half-contrast crossing; each edge
//          mapped to the plane of the box edge it is (the front face's, z = 0, or the
//          back of a side face the camera sees, z = −depth); their mid-point gives α
//   angle  Canny edges in a region of interest around the rod's previous position
//          (the pivot from this frame's cart, the angle from the last estimate ±
//          roi_margin_rad); of the Hough transform's (cv::HoughLines) strongest lines
//          in the expected angles that pass the pivot (voting only into the cells of
//          such lines, hough_near.h: the same lines), the one that ends where the
//          rod ends (brightest just past the tip against along the rod: a cable on the
//          wall behind the pivot runs on); along it, each image row's darkness
//          centroid across the rod locates its centre to sub-pixel; those centres
//          mapped to the rail plane and cv::fitLine (least squares) through them give θ
//
// A frame without a usable detection yields no estimate (counted by the caller);
// nothing is invented. Velocities come from VelocityByDifference: the backward
// difference of successive estimates, (q_k - q_j)/(t_k - t_j), which lags by half the
// interval (Δ/2 = 10 ms at the bench's rate) and amplifies noise by √2/Δ.
#pragma once

#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "engine/rig/bodies.h"
#include "engine/rig/pose.h"
#include "vision/optics/calibration.h"
#include "vision/optics/camera_model.h"
#include "vision/estimate/hough_near.h"

namespace twin::vision {

struct EstimatorConfig {
  double canny_low = 30.0;
  double canny_high = 90.0;
  int hough_threshold = 30;
  double roi_margin_rad = 0.35;  // around the last angle
  double max_angle_rad = 1.2;    // search range without a previous estimate

  template <class V>
  void Fields(V& v) {
    v.Field("canny_low", canny_low, core::Between(1, 1000), "Canny's lower hysteresis threshold");
    v.Field("canny_high", canny_high, core::Between(1, 1000), "Canny's upper threshold (≥ canny_low)");
    v.Field("hough_threshold", hough_threshold, core::Between(1, 1000), "votes a Hough line needs");
    v.Field("roi_margin_rad", roi_margin_rad, core::Between(0.02, 1.5), "search range around the last angle, rad");
  }
  std::optional<core::Problem> Validate() const {
    if (canny_high < canny_low) return core::Problem{"canny_high", "must be ≥ canny_low"};
    return std::nullopt;
  }
};

struct Detection {
  double alpha_m = 0.0;
  double theta_rad = 0.0;
  Pixel pivot;       // image of the pivot
  Pixel tip;         // image of the rod's tip along the fitted line
  int rod_rows = 0;  // rows that located the rod's centre
};

// An estimator given from outside the twin (a Python one) in the OpenCV estimator's
// place: a mono8 frame and its trigger time s_k to a detection (pivot, tip and rows
// may stay 0), or none
using ExternalEstimator = std::function<std::optional<Detection>(const cv::Mat& frame, double t_s)>;

class Estimator {
 public:
  Estimator(const Calibration& calibration, const rig::Bodies& geometry, const EstimatorConfig& config);
  // Told each region of the frame before the estimator reads it, for a frame whose
  // pixels are converted when first asked for (CameraSensor::ExposeDeferred)
  using PixelDemand = std::function<void(const cv::Rect&)>;
  // mono8 frame of the camera's size; no value when the cart or the rod is not found
  std::optional<Detection> Estimate(const cv::Mat& frame, const PixelDemand& demand = {});
  void Reset() { last_theta_.reset(); }

 private:
  // the cart's two edges in the band, pixels
  std::optional<std::pair<double, double>> CartEdges(const cv::Mat& frame) const;
  // the image region the rod can be in, for angles center ± margin
  std::optional<cv::Rect> RodRegion(const Detection& det, double center, double margin) const;
  // the most-voted Hough line there within the expected angles
  static constexpr int kHoughCandidates = 8;  // lines through the pivot compared by RodEndContrast
  std::optional<double> HoughAngle(const cv::Mat& frame, const cv::Rect& roi, const Detection& det, double center,
                                   double margin) const;
  // the Hough table's rows (hough_near.h) that can hold a line HoughAngle accepts; none
  // for all of them
  std::vector<HoughRows> HoughBands(const cv::Rect& roi, const Detection& det, double center, double margin) const;
  // the world angles of the Hough lines (ρ, φ) of the region `roi`, pointing up the rod
  std::vector<double> LineWorldAngles(const std::vector<cv::Vec2d>& lines, const cv::Rect& roi) const;
  // that of the line through the pivot in Hough row n
  double RowWorldAngle(int row, const cv::Rect& roi, const Detection& det) const;
  double RodEndContrast(const cv::Mat& frame, const Detection& det, double theta) const;
  // the angle to sub-pixel, and the rod rows it came from
  std::optional<std::pair<double, int>> RefinedAngle(const cv::Mat& frame, const Detection& det, double theta) const;
  Calibration calib_;
  rig::Bodies geometry_;
  EstimatorConfig config_;
  int band_top_ = 0, band_bottom_ = 0;
  std::optional<double> last_theta_;
  void Need(const cv::Rect& region) const {
    if (demand_ && *demand_) (*demand_)(region);
  }
  const PixelDemand* demand_ = nullptr;  // Estimate's, while it runs
};

struct StateEstimate {
  double alpha_m = 0, theta_rad = 0, alpha_dot_mps = 0, theta_dot_radps = 0;
};

class VelocityByDifference {
 public:
  // the first estimate has zero velocity
  StateEstimate Update(double t_s, double alpha_m, double theta_rad);

 private:
  bool has_last_ = false;
  double t_ = 0, alpha_ = 0, theta_ = 0;
};

}  // namespace twin::vision
