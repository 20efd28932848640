#include "vigil/detect/detector.hpp"

#include <opencv2/imgproc.hpp>

namespace vigil::detect {

cv::Mat1b alarm_mask(const FrameResult& result, cv::Size size) {
  cv::Mat1b mask(size, 0);
  for (const auto& r : result.regions)
    if (r.alarm) mask(r.bbox).setTo(255, r.mask);
  return mask;
}

FrameResult FrameDifferenceFloor::process(const cv::Mat& bgr, double) {
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw std::invalid_argument("the floor detector takes 8-bit BGR frames");
  cv::Mat1b grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  FrameResult out;
  if (!previous_.empty() && previous_.size() == grey.size()) {
    cv::Mat1b moving;
    cv::absdiff(grey, previous_, moving);
    cv::threshold(moving, moving, threshold_grey_, 255, cv::THRESH_BINARY);
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(moving, labels, stats, centroids, 8, CV_32S);
    for (int k = 1; k < n; ++k) {
      if (stats.at<int>(k, cv::CC_STAT_AREA) < min_pixels_) continue;
      Region r;
      r.track_id = k;
      r.bbox = {stats.at<int>(k, cv::CC_STAT_LEFT), stats.at<int>(k, cv::CC_STAT_TOP),
                stats.at<int>(k, cv::CC_STAT_WIDTH), stats.at<int>(k, cv::CC_STAT_HEIGHT)};
      r.mask = cv::Mat1b(labels(r.bbox) == k);
      r.pixel_count = stats.at<int>(k, cv::CC_STAT_AREA);
      r.score = 1.0;
      r.alarm = true;
      out.regions.push_back(std::move(r));
    }
  }
  previous_ = grey;
  return out;
}

}  // namespace vigil::detect
