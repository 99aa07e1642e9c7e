#include "core/geometry/pcl_reference.h"

#include <pcl/features/integral_image_normal.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <tbb/info.h>

#include <cmath>
#include <limits>

#include "core/error/errors.h"

namespace tof {

cv::Mat pclNormals(const cv::Mat& points, PclNormalMethod method, double radius, float windowPixels) {
  if (points.type() != CV_32FC3) throw InvalidArgumentError("PCL normals need an organized CV_32FC3 cloud");
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->width = static_cast<std::uint32_t>(points.cols);
  cloud->height = static_cast<std::uint32_t>(points.rows);
  cloud->is_dense = false;
  cloud->resize(static_cast<size_t>(points.cols) * static_cast<size_t>(points.rows));
  for (int y = 0; y < points.rows; ++y)
    for (int x = 0; x < points.cols; ++x) {
      const cv::Vec3f p = points.at<cv::Vec3f>(y, x);
      (*cloud)[static_cast<size_t>(y * points.cols + x)] = pcl::PointXYZ(p[0], p[1], p[2]);
    }
  pcl::PointCloud<pcl::Normal> normals;
  if (method == PclNormalMethod::KdTreeRadius) {
    pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne(static_cast<unsigned>(tbb::info::default_concurrency()));
    ne.setInputCloud(cloud);
    ne.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
    ne.setRadiusSearch(radius);
    ne.setViewPoint(0, 0, 0);
    ne.compute(normals);
  } else {
    pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
    ne.setNormalEstimationMethod(ne.AVERAGE_3D_GRADIENT);
    ne.setNormalSmoothingSize(windowPixels);
    ne.setMaxDepthChangeFactor(0.02f);
    ne.setInputCloud(cloud);
    ne.compute(normals);
  }
  cv::Mat out(points.size(), CV_32FC3, cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
  for (int y = 0; y < points.rows; ++y)
    for (int x = 0; x < points.cols; ++x) {
      const pcl::Normal& n = normals[static_cast<size_t>(y * points.cols + x)];
      if (!std::isfinite(n.normal_x) || !std::isfinite(points.at<cv::Vec3f>(y, x)[2])) continue;
      cv::Vec3f v(n.normal_x, n.normal_y, n.normal_z);
      if (v.dot(points.at<cv::Vec3f>(y, x)) > 0) v = -v;
      out.at<cv::Vec3f>(y, x) = v;
    }
  return out;
}

}  // namespace tof
