#include "core/geometry/fpfh.h"

#include <pcl/features/fpfh_omp.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <tbb/info.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error/errors.h"

namespace tof {

cv::Mat computeFpfh(const cv::Mat& points, const cv::Mat& normals, double radius, int step, const JobControl& job) {
  if (points.type() != CV_32FC3 || normals.type() != CV_32FC3 || points.size() != normals.size())
    throw InvalidArgumentError("FPFH needs an organized cloud and normals (CV_32FC3) of one size");
  if (!(radius > 0)) throw InvalidArgumentError("the FPFH radius must be positive");
  if (step < 1) throw InvalidArgumentError("the FPFH grid step must be at least 1");
  const int gw = (points.cols + step - 1) / step, gh = (points.rows + step - 1) / step;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr cloudNormals(new pcl::PointCloud<pcl::Normal>);
  std::vector<int> gridIndex;  // grid cell of each cloud point
  for (int gy = 0; gy < gh; ++gy)
    for (int gx = 0; gx < gw; ++gx) {
      const cv::Vec3f p = points.at<cv::Vec3f>(gy * step, gx * step);
      const cv::Vec3f n = normals.at<cv::Vec3f>(gy * step, gx * step);
      if (!std::isfinite(p[2]) || !std::isfinite(n[0])) continue;
      cloud->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
      pcl::Normal pn;
      pn.normal_x = n[0], pn.normal_y = n[1], pn.normal_z = n[2];
      cloudNormals->push_back(pn);
      gridIndex.push_back(gy * gw + gx);
    }
  cv::Mat out(gh * gw, kFpfhBins, CV_32FC1, cv::Scalar(NAN));
  if (cloud->empty()) return out;
  job.checkCancelled();
  pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> fpfh(
      static_cast<unsigned>(tbb::info::default_concurrency()));
  fpfh.setInputCloud(cloud);
  fpfh.setInputNormals(cloudNormals);
  fpfh.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  fpfh.setRadiusSearch(radius);
  pcl::PointCloud<pcl::FPFHSignature33> hist;
  fpfh.compute(hist);
  for (size_t i = 0; i < hist.size(); ++i) {
    float* row = out.ptr<float>(gridIndex[i]);
    bool finite = true;
    for (int k = 0; k < kFpfhBins; ++k) finite = finite && std::isfinite(hist[i].histogram[k]);
    if (finite)
      for (int k = 0; k < kFpfhBins; ++k) row[k] = hist[i].histogram[k];
  }
  return out;
}

}  // namespace tof
