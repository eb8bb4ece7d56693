#include "fg/sim/contact_sheet.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace fg::sim {

cv::Mat contact_sheet(const std::vector<cv::Mat>& frames, int picks, int per_row, double scale) {
  const int n = static_cast<int>(frames.size());
  if (n == 0 || picks <= 0 || per_row <= 0) return {};
  picks = std::min(picks, n);
  std::vector<cv::Mat> rows, row;
  for (int k = 0; k < picks; ++k) {
    cv::Mat small;
    cv::resize(frames[static_cast<size_t>(k * (n - 1) / std::max(1, picks - 1))], small, {}, scale, scale);
    row.push_back(small);
    if (static_cast<int>(row.size()) == per_row || k == picks - 1) {
      while (static_cast<int>(row.size()) < per_row) row.push_back(cv::Mat::zeros(small.size(), small.type()));
      cv::Mat r;
      cv::hconcat(row, r);
      rows.push_back(r);
      row.clear();
    }
  }
  cv::Mat sheet;
  cv::vconcat(rows, sheet);
  return sheet;
}

}  // namespace fg::sim
