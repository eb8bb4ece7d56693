// A contact sheet: up to `picks` images spread evenly over a sequence, `per_row` to a row, scaled.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace fg::sim {

// All images must have the same size and type; returns an empty Mat for an empty sequence.
cv::Mat contact_sheet(const std::vector<cv::Mat>& frames, int picks = 12, int per_row = 4, double scale = 0.5);

}  // namespace fg::sim
