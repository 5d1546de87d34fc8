#pragma once
// OpenCV's core and imgproc headers, without the C++20 enum-arithmetic warnings OpenCV 4.6's
// headers raise (the warnings are theirs). Image files go through image_files.hpp instead of
// imgcodecs.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-enum-enum-conversion"
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#pragma GCC diagnostic pop
