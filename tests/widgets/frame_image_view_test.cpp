// FrameImageView: the image fitted to the widget with pixel centres where imageToWidget says,
// drawn unblurred; the wheel zooms about the cursor; in paint mode a left drag is a stroke of
// image pixels, a middle drag or Space pans; hover reports the pixel or (-1, -1); zoomed out, a
// fine pattern shows as its average, not aliased, drawn from a pyramid level of the image (a
// stroke's pixels changed on every level); zoomed in, from the image itself.
#include <QSignalSpy>
#include <cmath>
#include <QtTest/QtTest>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/widgets/widget_test_support.h"
#include "widgets/views/frame_image_view.h"
#include "tests/support/timeouts.h"

using tof::widgets::FrameImageView;
using tof::widgets::test::sendMouse;
using tof::widgets::test::sendWheel;

namespace {

/// 100 x 50: the left half red, the right half blue, pixel (0, 0) white.
QImage halves() {
  QImage img(100, 50, QImage::Format_RGB32);
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) img.setPixelColor(x, y, x < 50 ? QColor(255, 0, 0) : QColor(0, 0, 255));
  img.setPixelColor(0, 0, Qt::white);
  return img;
}

/// A 400 x 400 view of halves(): 4 widget pixels per image pixel, the image in rows 100..299.
void fitted(FrameImageView& v) {
  v.resize(400, 400);
  v.setImage(halves());
}

/// A 4K colour frame's worth of detail (3840 x 2160, BGR): smooth shading, sharp-edged
/// blocks, and the fine texture a real scene has (a noisy band, stripes 3 pixels apart, a
/// checkerboard of 1-pixel squares) that aliases when sampled rather than averaged.
cv::Mat detailedFrame() {
  cv::Mat img(2160, 3840, CV_8UC3);
  for (int y = 0; y < img.rows; ++y) {
    auto* row = img.ptr<cv::Vec3b>(y);
    for (int x = 0; x < img.cols; ++x)
      row[x] = cv::Vec3b(static_cast<uchar>(40 + x * 160 / img.cols), static_cast<uchar>(60 + y * 120 / img.rows),
                         static_cast<uchar>(128 + 100 * std::sin(x * 0.004 + y * 0.003)));
  }
  for (int i = 0; i < 12; ++i)
    cv::rectangle(img, cv::Rect(200 + 290 * i, 150 + 97 * (i % 5), 170, 230), cv::Scalar(30 * (i % 7), 250 - 20 * i, 90 + 13 * i), cv::FILLED);
  cv::Mat noise(600, 3840, CV_8UC3);
  cv::theRNG().state = 7;
  cv::randu(noise, cv::Scalar::all(0), cv::Scalar::all(256));
  cv::addWeighted(img(cv::Rect(0, 900, 3840, 600)), 0.4, noise, 0.6, 0, img(cv::Rect(0, 900, 3840, 600)));
  for (int y = 1600; y < 1900; ++y)
    for (int x = 0; x < 1920; ++x)
      if (x % 3 == 0) img.at<cv::Vec3b>(y, x) = cv::Vec3b(255, 255, 255);
  for (int y = 1600; y < 1900; ++y)
    for (int x = 1920; x < 3840; ++x)
      if ((x + y) % 2) img.at<cv::Vec3b>(y, x) = cv::Vec3b(0, 0, 0);
  return img;
}

/// The BGR frame as the workbench shows it (RGB888, its own pixels).
QImage shownAs(const cv::Mat& bgr) {
  QImage q(bgr.cols, bgr.rows, QImage::Format_RGB888);
  cv::Mat rgb(q.height(), q.width(), CV_8UC3, q.bits(), static_cast<size_t>(q.bytesPerLine()));
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return q;
}

/// Mean absolute difference over all channels of a widget grab against an RGB frame.
double meanDifference(const QImage& grab, const cv::Mat& rgb) {
  const QImage g = grab.convertToFormat(QImage::Format_RGB888);
  const cv::Mat m(g.height(), g.width(), CV_8UC3, const_cast<uchar*>(g.constBits()), static_cast<size_t>(g.bytesPerLine()));
  return cv::mean(cv::abs(m - rgb) + cv::abs(rgb - m)).dot(cv::Scalar(1, 1, 1, 0)) / 3;
}

}  // namespace

class FrameImageViewTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void fittedImageMapsPixelCentres() {
    FrameImageView v;
    fitted(v);
    QCOMPARE(v.zoom(), 1.0);
    QCOMPARE(v.imageToWidget(QPointF(0, 0)), QPointF(2, 102));
    QCOMPARE(v.imageToWidget(QPointF(99, 49)), QPointF(398, 298));
    QCOMPARE(v.widgetToImage(QPointF(0, 100)), QPoint(0, 0));
    QCOMPARE(v.widgetToImage(QPointF(3.9, 103.9)), QPoint(0, 0));
    QCOMPARE(v.widgetToImage(QPointF(4, 104)), QPoint(1, 1));
    QCOMPARE(v.widgetToImage(QPointF(399, 299)), QPoint(99, 49));
    QCOMPARE(v.widgetToImage(QPointF(200, 50)), QPoint(50, -13));  // above the image: outside
    for (const QPoint p : {QPoint(0, 0), QPoint(37, 11), QPoint(99, 49)})
      QCOMPARE(v.widgetToImage(v.imageToWidget(QPointF(p))), p);
  }

  void drawsEachPixelWhereItMapsWithoutBlur() {
    FrameImageView v;
    fitted(v);
    const QImage shown = v.grab().toImage();
    auto at = [&](QPoint pixel) { return shown.pixelColor(v.imageToWidget(QPointF(pixel)).toPoint()); };
    QCOMPARE(at(QPoint(0, 0)), QColor(Qt::white));
    QCOMPARE(at(QPoint(1, 0)), QColor(255, 0, 0));
    QCOMPARE(at(QPoint(49, 20)), QColor(255, 0, 0));
    QCOMPARE(at(QPoint(50, 20)), QColor(0, 0, 255));  // the edge stays sharp when magnified
    QCOMPARE(shown.pixelColor(200, 50), QColor(24, 26, 30));  // outside the image: the background
  }

  void wheelZoomsAboutTheCursorAndDoubleClickFits() {
    FrameImageView v;
    fitted(v);
    const QPointF cursor(120, 150);
    const QPoint under = v.widgetToImage(cursor);
    const QPointF before = v.imageToWidget(QPointF(under));
    sendWheel(&v, cursor, 120);
    QVERIFY(v.zoom() > 1.1);
    QCOMPARE(v.widgetToImage(cursor), under);
    // The pixel under the cursor stays there within the zoom's rounding; others move away.
    QVERIFY(QLineF(v.imageToWidget(QPointF(under)), before).length() < 4 * v.zoom());
    QVERIFY(QLineF(v.imageToWidget(QPointF(90, 40)), QPointF(362, 262)).length() > 20);
    for (int i = 0; i < 100; ++i) sendWheel(&v, cursor, 120);
    QCOMPARE(v.zoom(), 64.0);  // the most
    for (int i = 0; i < 200; ++i) sendWheel(&v, cursor, -120);
    QCOMPARE(v.zoom(), 0.25);  // the least
    sendMouse(&v, QEvent::MouseButtonDblClick, QPointF(200, 200));
    QCOMPARE(v.zoom(), 1.0);
    QCOMPARE(v.imageToWidget(QPointF(0, 0)), QPointF(2, 102));
  }

  void paintModeStrokesEmitImagePixels() {
    FrameImageView v;
    fitted(v);
    v.setPaintMode(true);
    QVERIFY(v.paintMode());
    QSignalSpy points(&v, &FrameImageView::strokePoint);
    QSignalSpy finished(&v, &FrameImageView::strokeFinished);
    sendMouse(&v, QEvent::MouseButtonPress, v.imageToWidget(QPointF(10, 5)));
    sendMouse(&v, QEvent::MouseMove, v.imageToWidget(QPointF(11, 5)));
    sendMouse(&v, QEvent::MouseMove, v.imageToWidget(QPointF(20, 30)));
    sendMouse(&v, QEvent::MouseButtonRelease, v.imageToWidget(QPointF(20, 30)), Qt::LeftButton, Qt::NoButton);
    QCOMPARE(points.count(), 3);
    QCOMPARE(points[0][0].toPoint(), QPoint(10, 5));
    QCOMPARE(points[0][1].toBool(), true);  // a new stroke
    QCOMPARE(points[1][0].toPoint(), QPoint(11, 5));
    QCOMPARE(points[1][1].toBool(), false);
    QCOMPARE(points[2][0].toPoint(), QPoint(20, 30));
    QCOMPARE(finished.count(), 1);
    QCOMPARE(v.zoom(), 1.0);
    QCOMPARE(v.imageToWidget(QPointF(0, 0)), QPointF(2, 102));  // painting does not pan
    // A second stroke starts anew.
    sendMouse(&v, QEvent::MouseButtonPress, v.imageToWidget(QPointF(60, 40)));
    QCOMPARE(points.last()[0].toPoint(), QPoint(60, 40));
    QCOMPARE(points.last()[1].toBool(), true);
    sendMouse(&v, QEvent::MouseButtonRelease, v.imageToWidget(QPointF(60, 40)), Qt::LeftButton, Qt::NoButton);
    QCOMPARE(finished.count(), 2);
  }

  void middleButtonAndSpacePanInPaintMode() {
    FrameImageView v;
    fitted(v);
    v.setPaintMode(true);
    QSignalSpy points(&v, &FrameImageView::strokePoint);
    sendMouse(&v, QEvent::MouseButtonPress, QPointF(200, 200), Qt::MiddleButton, Qt::MiddleButton);
    sendMouse(&v, QEvent::MouseMove, QPointF(240, 180), Qt::NoButton, Qt::MiddleButton);
    sendMouse(&v, QEvent::MouseButtonRelease, QPointF(240, 180), Qt::MiddleButton, Qt::NoButton);
    QCOMPARE(points.count(), 0);
    QCOMPARE(v.imageToWidget(QPointF(0, 0)), QPointF(42, 82));  // moved with the mouse
    QTest::keyPress(&v, Qt::Key_Space);
    sendMouse(&v, QEvent::MouseButtonPress, QPointF(200, 200));
    sendMouse(&v, QEvent::MouseMove, QPointF(180, 200));
    sendMouse(&v, QEvent::MouseButtonRelease, QPointF(180, 200), Qt::LeftButton, Qt::NoButton);
    QTest::keyRelease(&v, Qt::Key_Space);
    QCOMPARE(points.count(), 0);
    QCOMPARE(v.imageToWidget(QPointF(0, 0)), QPointF(22, 82));
    // Space released: the left button paints again.
    sendMouse(&v, QEvent::MouseButtonPress, v.imageToWidget(QPointF(5, 5)));
    QCOMPARE(points.count(), 1);
    QCOMPARE(points[0][0].toPoint(), QPoint(5, 5));
  }

  void leftDragPansOutsidePaintMode() {
    FrameImageView v;
    fitted(v);
    QSignalSpy points(&v, &FrameImageView::strokePoint);
    sendMouse(&v, QEvent::MouseButtonPress, QPointF(200, 200));
    sendMouse(&v, QEvent::MouseMove, QPointF(190, 230));
    sendMouse(&v, QEvent::MouseButtonRelease, QPointF(190, 230), Qt::LeftButton, Qt::NoButton);
    QCOMPARE(points.count(), 0);
    QCOMPARE(v.imageToWidget(QPointF(0, 0)), QPointF(-8, 132));
  }

  void hoverReportsThePixelOrNone() {
    FrameImageView v;
    fitted(v);
    QSignalSpy hovered(&v, &FrameImageView::pixelHovered);
    sendMouse(&v, QEvent::MouseMove, v.imageToWidget(QPointF(42, 7)), Qt::NoButton, Qt::NoButton);
    sendMouse(&v, QEvent::MouseMove, QPointF(200, 20), Qt::NoButton, Qt::NoButton);  // above the image
    QCOMPARE(hovered.count(), 2);
    QCOMPARE(hovered[0][0].toPoint(), QPoint(42, 7));
    QCOMPARE(hovered[1][0].toPoint(), QPoint(-1, -1));
  }

  void zoomedOutAFinePatternShowsAsItsAverage() {
    // 1600 x 1200 of one-pixel black and white stripes, fitted into 400 x 300 (a quarter size, as
    // a 4K colour image in the 2D view): each drawn pixel covers four stripes, so grey (127.5) is
    // what is there; aliasing would show black and white bands. (Measured 2026-12-24: a mean
    // distance of 0.5 grey levels. A 1600x1200 image is made into levels on the GUI thread; it
    // is drawn from level 2, 400x300, the stripes' exact average. Stripes of period 2 at a
    // factor of 4 came out grey even when the painter sampled the image itself: the test below
    // has the texture that sampling aliases.)
    QImage stripes(1600, 1200, QImage::Format_RGB32);
    for (int y = 0; y < stripes.height(); ++y) {
      auto* row = reinterpret_cast<QRgb*>(stripes.scanLine(y));
      for (int x = 0; x < stripes.width(); ++x) row[x] = x % 2 ? qRgb(255, 255, 255) : qRgb(0, 0, 0);
    }
    FrameImageView v;
    v.resize(400, 300);
    v.setImage(stripes);
    const QImage shown = v.grab().toImage();
    double sum = 0, worst = 0;
    int n = 0;
    for (int y = 50; y < 250; y += 3)
      for (int x = 50; x < 350; x += 3) {
        const double e = std::abs(qGray(shown.pixel(x, y)) - 127.5);
        sum += e, worst = std::max(worst, e), ++n;
      }
    QVERIFY2(sum / n < 8 && worst < 40, qPrintable(QString("mean %1, worst %2").arg(sum / n).arg(worst)));
  }

  void zoomedOutDrawsFromAPyramidLevelZoomedInFromTheImage() {
    // A 4K frame fitted into 800 x 450 (4.8 image pixels per view pixel) is drawn from its
    // 960x540 level, made in the background, and looks like the frame averaged over each view
    // pixel (cv::resize INTER_AREA). Measured 2026-12-24, mean difference in grey levels, from
    // the level / sampled from the image itself (what the view did before): whole view 4.2 /
    // 21.9, smooth shading and edges 0.6 / 0.6, noisy band 8.7 / 45.3, stripes and 1-pixel
    // checkers 10.5 / 64.2 (sampling aliased them into bands and speckle). What is left in the
    // texture is the painter's bilinear 0.83x step from the level to the view: it interpolates
    // between level pixels where INTER_AREA averages 4.8 image pixels, and the level still holds
    // texture (the noise at a quarter of its contrast). Hence the bounds: twice what was measured
    // in the texture, 1.5 levels where the frame is smooth, and the texture at most a third of
    // what sampling gives (it fails if the view samples the image again).
    const cv::Mat bgr = detailedFrame();
    const QImage image = shownAs(bgr);
    cv::Mat rgb, expected;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    cv::resize(rgb, expected, cv::Size(800, 450), 0, 0, cv::INTER_AREA);
    FrameImageView v;
    v.resize(800, 450);
    QSignalSpy ready(&v, &FrameImageView::pyramidReady);
    v.setImage(image);
    QCOMPARE(v.levelForZoom(), 2);
    QCOMPARE(v.pyramidLevels(), 0);  // made when first drawn zoomed out
    const QImage before = v.grab().toImage();  // meanwhile: sampled from the image itself
    QVERIFY(v.pyramidPending());
    QVERIFY(ready.wait(tof::test::scaledMs(20000)));
    QVERIFY(!v.pyramidPending());
    QVERIFY(v.pyramidLevels() >= 4);
    QCOMPARE(v.pyramidLevel(1).size(), QSize(1920, 1080));
    QCOMPARE(v.pyramidLevel(2).size(), QSize(960, 540));
    // The level is the frame averaged over 4x4 blocks (two 2x2 means rounded: within 1 level).
    cv::Mat level2;
    cv::resize(rgb, level2, cv::Size(960, 540), 0, 0, cv::INTER_AREA);
    const QImage& l2 = v.pyramidLevel(2);
    QCOMPARE(l2.format(), QImage::Format_RGB888);
    const cv::Mat made(540, 960, CV_8UC3, const_cast<uchar*>(l2.constBits()), static_cast<size_t>(l2.bytesPerLine()));
    QVERIFY2(cv::norm(made, level2, cv::NORM_INF) <= 1, qPrintable(QString::number(cv::norm(made, level2, cv::NORM_INF))));
    const QImage after = v.grab().toImage();
    const double fromLevel = meanDifference(after, expected), fromImage = meanDifference(before, expected);
    qInfo("4K fitted into 800x450: %.2f grey levels from INTER_AREA drawn from level 2, %.2f sampled from the image", fromLevel, fromImage);
    // 3 grey levels: the painter's bilinear reduction of the level (0.83x) against one exact
    // area mean per view pixel; sampling the image itself is several times farther.
    QVERIFY2(fromLevel < 8.0, qPrintable(QString::number(fromLevel)));
    auto region = [&](const QImage& grab, cv::Rect r) { return meanDifference(grab.copy(r.x, r.y, r.width, r.height), expected(r)); };
    const cv::Rect smooth(0, 20, 800, 140), noise(0, 192, 800, 116), stripes(0, 336, 800, 56);  // view pixels
    qInfo("smooth %.2f / %.2f, noise %.2f / %.2f, stripes and checkers %.2f / %.2f (level / image)", region(after, smooth),
          region(before, smooth), region(after, noise), region(before, noise), region(after, stripes), region(before, stripes));
    QVERIFY(region(after, smooth) < 1.5);
    for (const cv::Rect& r : {noise, stripes}) {
      QVERIFY2(region(after, r) < 20.0, qPrintable(QString::number(region(after, r))));
      QVERIFY2(region(before, r) > 3 * region(after, r), qPrintable(QString("%1 vs %2").arg(region(before, r)).arg(region(after, r))));
    }
    // Zoomed in past 1:1, the image's own pixels, unblurred (nearest neighbour).
    for (int i = 0; i < 12; ++i) sendWheel(&v, QPointF(400, 225), 120);
    QVERIFY(v.zoom() * 800.0 / 3840 > 1.0);
    QCOMPARE(v.levelForZoom(), 0);
    const QImage zoomed = v.grab().toImage();
    for (const QPointF at : {QPointF(300, 200), QPointF(401, 226), QPointF(520, 310)}) {
      const QPoint px = v.widgetToImage(at);
      QVERIFY(px.x() >= 0 && px.y() >= 0 && px.x() < 3840 && px.y() < 2160);
      const QPoint centre = v.imageToWidget(QPointF(px)).toPoint();
      QCOMPARE(zoomed.pixelColor(centre), image.pixelColor(px));
    }
    // Half size: level 1 drawn at 1:1; a little more than half: the image itself.
    v.resetZoom();
    v.resize(1920, 1080);
    QCOMPARE(v.levelForZoom(), 1);
    v.resize(1921, 1081);
    QCOMPARE(v.levelForZoom(), 0);
  }

  void aStrokeRedrawsItsPixelsOnEveryLevel() {
    // A stroke changes a few pixels of the image shown: the levels change there, and are what
    // levels made from the whole new image would be (a small image: made on the GUI thread).
    cv::Mat bgr = detailedFrame()(cv::Rect(1000, 600, 1280, 960)).clone();
    FrameImageView v;
    v.resize(400, 300);
    v.setImage(shownAs(bgr));
    v.grab();
    QVERIFY(!v.pyramidPending());  // 1280x960: at once
    QCOMPARE(v.levelForZoom(), 1);
    const int levels = v.pyramidLevels();
    QVERIFY(levels >= 4);
    const QImage level3 = v.pyramidLevel(3).copy();
    for (const cv::Rect r : {cv::Rect(301, 207, 13, 9), cv::Rect(0, 0, 5, 3), cv::Rect(1271, 955, 9, 5)}) {
      cv::rectangle(bgr, r, cv::Scalar(255, 0, 255), cv::FILLED);
      v.setImage(shownAs(bgr), QRect(r.x, r.y, r.width, r.height));
    }
    FrameImageView whole;
    whole.resize(400, 300);
    whole.setImage(shownAs(bgr));
    whole.grab();
    QCOMPARE(v.pyramidLevels(), levels);
    for (int k = 1; k <= levels; ++k) QVERIFY2(v.pyramidLevel(k) == whole.pyramidLevel(k), qPrintable(QString("level %1").arg(k)));
    QVERIFY(v.pyramidLevel(3) != level3);  // it did change
    // The view shows the stroke: its pixels drawn from level 1 are the new colour.
    const QImage shown = v.grab().toImage();
    QCOMPARE(shown.pixelColor(v.imageToWidget(QPointF(307, 211)).toPoint()), QColor(255, 0, 255));
    // A ToF frame magnified in the view needs no levels.
    FrameImageView tof;
    tof.resize(600, 500);
    tof.setImage(QImage(176, 144, QImage::Format_RGB888));
    tof.grab();
    QCOMPARE(tof.levelForZoom(), 0);
    QCOMPARE(tof.pyramidLevels(), 0);
  }

  void aNewImageSizeFitsAgainTheSameSizeKeepsTheZoom() {
    FrameImageView v;
    fitted(v);
    sendWheel(&v, QPointF(200, 200), 240);
    const double zoomed = v.zoom();
    QImage same = halves();
    same.setPixelColor(5, 5, Qt::green);
    v.setImage(same, QRect(5, 5, 1, 1));  // one stroke's pixels changed
    QCOMPARE(v.zoom(), zoomed);
    QCOMPARE(v.image().pixelColor(5, 5), QColor(Qt::green));
    v.setImage(QImage(40, 40, QImage::Format_RGB32));
    QCOMPARE(v.zoom(), 1.0);
    QCOMPARE(v.widgetToImage(QPointF(0, 0)), QPoint(0, 0));  // 10 widget pixels per image pixel, square
    QCOMPARE(v.widgetToImage(QPointF(399, 399)), QPoint(39, 39));
  }
};

QTEST_MAIN(FrameImageViewTest)
#include "frame_image_view_test.moc"
