// PointCloudView's captions (the Objects workspace's class tags over each box in 3D): a tag whose
// object is at the view's edge is drawn whole, shifted inwards, not cut at the edge (issue 23's
// "computer mouse 92 %" tag was cut at the left edge); a tag whose object is out of view is not
// pulled into view. A frame without lines, tags or marker, as most frames are while scrubbing,
// renders nothing for them (a render of a 1280x720 frame's cloud takes 60-200 ms on software GL).
#include <QTimer>
#include <QWindow>
#include <QtTest/QtTest>
#include <cmath>
#include <opencv2/core.hpp>

#include "widgets/views/point_cloud_view.h"

using tof::widgets::PointCloudView;

namespace {

constexpr int kColumns = 1500;  // 2 mm apart: about 0.7 px each in a 400 px wide view

/// A flat strip 3 m wide at 1 m, far wider than the view, so some column of it projects onto
/// any x of the view.
cv::Mat wideStrip() {
  cv::Mat points(30, kColumns, CV_32FC3);
  for (int r = 0; r < points.rows; ++r)
    for (int c = 0; c < points.cols; ++c)
      points.at<cv::Vec3f>(r, c) = cv::Vec3f(-1.5f + 3.0f * c / (kColumns - 1), -0.05f + 0.1f * r / (points.rows - 1), 1.0f);
  return points;
}

/// Where the tag's plate (pure magenta) is drawn: its pixel count and bounding box.
struct Plate {
  int pixels = 0;
  QRect box;
};

Plate plateIn(const QImage& image) {
  Plate p;
  int x0 = image.width(), y0 = image.height(), x1 = -1, y1 = -1;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QColor c = image.pixelColor(x, y);
      if (c.red() > 200 && c.blue() > 200 && c.green() < 80) {
        ++p.pixels;
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
    }
  if (p.pixels) p.box = QRect(QPoint(x0, y0), QPoint(x1, y1));
  return p;
}

}  // namespace

class PointCloudViewTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase();
  void cleanupTestCase() { delete view_; }
  void aTagAtTheEdgeIsDrawnWhole();
  void aTagOfAnObjectOutOfViewStaysOut();
  void noLinesTagsOrMarkerBeforeAndNoneNowRendersNothing();

 private:
  /// The view's plate after tagging the strip at column `column`, just over its top row.
  Plate tagAt(int column);
  /// The strip's column whose point is drawn at widget x in [from, to), or -1.
  int columnAtX(double from, double to) const;

  PointCloudView* view_ = nullptr;
  cv::Mat strip_;
};

void PointCloudViewTest::initTestCase() {
  view_ = new PointCloudView;
  view_->resize(400, 300);
  view_->show();
  QVERIFY(QTest::qWaitForWindowExposed(view_));
  strip_ = wideStrip();
  view_->setCloud(strip_, cv::Mat(strip_.size(), CV_8UC3, cv::Scalar(128, 128, 128)));
  view_->resetCamera();
}

Plate PointCloudViewTest::tagAt(int column) {
  // Over the strip, as a tag sits over its object's box (on the strip it would be hidden by its points).
  const cv::Vec3f at = strip_.at<cv::Vec3f>(0, column) - cv::Vec3f(0, 0.02f, 0);
  view_->setCaptions({at}, {QStringLiteral("computer mouse 92 %")}, {cv::Vec3b(255, 0, 255)});
  return plateIn(view_->grabFramebuffer());
}

int PointCloudViewTest::columnAtX(double from, double to) const {
  for (int c = 0; c < kColumns; ++c) {
    const QPointF p = view_->widgetPositionOf(QPoint(c, strip_.rows / 2));
    if (std::isfinite(p.x()) && p.x() >= from && p.x() < to) return c;
  }
  return -1;
}

void PointCloudViewTest::aTagAtTheEdgeIsDrawnWhole() {
  const int centre = columnAtX(195, 205), left = columnAtX(3, 6), right = columnAtX(view_->width() - 6, view_->width() - 3);
  QVERIFY2(centre >= 0 && left >= 0 && right >= 0, "the strip does not span the view");
  const Plate whole = tagAt(centre);
  QVERIFY2(whole.pixels > 500, qPrintable(QString("the tag drew %1 pixels").arg(whole.pixels)));
  const int w = whole.box.width();
  QVERIFY2(w > 60 && w < view_->width() - 20, qPrintable(QString("a %1 px wide tag").arg(w)));
  for (int column : {left, right}) {
    const Plate p = tagAt(column);
    const QString where = QString("tag at column %1: %2 of %3 pixels, box x %4..%5")
                              .arg(column).arg(p.pixels).arg(whole.pixels).arg(p.box.left()).arg(p.box.right());
    // Whole: as many pixels as the tag in the middle (a pixel either way from rounding), the same
    // width, and clear of both edges.
    QVERIFY2(std::abs(p.pixels - whole.pixels) <= whole.pixels / 50, qPrintable(where));
    QVERIFY2(std::abs(p.box.width() - w) <= 1, qPrintable(where));
    QVERIFY2(p.box.left() > 0 && p.box.right() < view_->width() - 1, qPrintable(where));
    // Still at its object: the edge it was shifted from is within a few pixels.
    if (column == left)
      QVERIFY2(p.box.left() <= 6, qPrintable(where));
    else
      QVERIFY2(p.box.right() >= view_->width() - 7, qPrintable(where));
  }
}

void PointCloudViewTest::aTagOfAnObjectOutOfViewStaysOut() {
  // An object 60 px beyond the left edge: its tag is not pulled in (at most the part of it
  // that reaches over the edge shows, as without the shift).
  const int centre = columnAtX(195, 205), column = columnAtX(-62, -58);
  QVERIFY2(centre >= 0 && column >= 0, "the strip does not span the view");
  const Plate whole = tagAt(centre), out = tagAt(column);
  const QString where = QString("%1 of %2 pixels, box x %3..%4").arg(out.pixels).arg(whole.pixels).arg(out.box.left()).arg(out.box.right());
  QVERIFY2(out.pixels < whole.pixels * 0.8, qPrintable(where));
  if (out.pixels) QVERIFY2(out.box.left() == 0, qPrintable(where));  // cut at the edge, where its object is
}

namespace {

/// Counts the renders the view's window is asked for (its update requests).
struct RenderCounter : QObject {
  int renders = 0;
  bool eventFilter(QObject*, QEvent* e) override {
    if (e->type() == QEvent::UpdateRequest) ++renders;
    return false;
  }
};

/// Lets the event loop run for `ms` (a render asked for before is delivered within it: the
/// window's update timer is a frame, 16 ms).
bool settle(int ms) {
  bool done = false;
  QTimer::singleShot(ms, [&done] { done = true; });
  return QTest::qWaitFor([&done] { return done; }, 10 * ms + 5000);
}

}  // namespace

void PointCloudViewTest::noLinesTagsOrMarkerBeforeAndNoneNowRendersNothing() {
  RenderCounter counter;
  view_->renderWindow()->installEventFilter(&counter);
  view_->setCaptions({}, {}, {});  // the tests before left a tag: removing it renders
  view_->setLines({}, {}, {});
  view_->setMarker(cv::Vec3f(NAN, NAN, NAN));
  QVERIFY(settle(150));
  QVERIFY(counter.renders >= 1);
  // Scrubbing: each frame's objects (none) and hover marker (none) are given again.
  counter.renders = 0;
  for (int frame = 0; frame < 3; ++frame) {
    view_->setLines({}, {}, {});
    view_->setCaptions({}, {}, {});
    view_->setMarker(cv::Vec3f(NAN, NAN, NAN));
    QVERIFY(settle(100));
  }
  QCOMPARE(counter.renders, 0);
  // A line, then none again: each is a change, and renders.
  view_->setLines({cv::Vec3f(0, 0, 1)}, {cv::Vec3f(0.1f, 0, 1)}, {cv::Vec3b(0, 255, 0)});
  QVERIFY(settle(100));
  QCOMPARE(counter.renders, 1);
  view_->setLines({}, {}, {});
  QVERIFY(settle(100));
  QCOMPARE(counter.renders, 2);
  view_->renderWindow()->removeEventFilter(&counter);
}

int main(int argc, char** argv) {
  tof::widgets::setDefaultSurfaceFormatForVtk();  // before the application, as the workbench does
  QApplication app(argc, argv);
  PointCloudViewTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "point_cloud_view_test.moc"
