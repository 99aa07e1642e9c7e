// vtk_glew.h must come before any Qt or GL header (platform.md).
#include <vtk_glew.h>

#include "widgets/views/point_cloud_view.h"
#include "widgets/views/point_cloud_render_window.h"
#include "widgets/common/latest_job.h"

#include <vtkActor.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkIdTypeArray.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkOpenGLState.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTextProperty.h>
#include <vtkTextRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QSurfaceFormat>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <vector>

namespace tof::widgets {

struct PointCloudView::Impl {
  std::unique_ptr<RenderSurface> gl;  // its window is owned by the container widget
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkGenericRenderWindowInteractor> interactor;
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkPolyData> cloud;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
  vtkNew<vtkPolyData> lines;
  vtkNew<vtkPolyDataMapper> linesMapper;
  vtkNew<vtkActor> linesActor;
  vtkNew<vtkSphereSource> markerSource;
  vtkNew<vtkPolyDataMapper> markerMapper;
  vtkNew<vtkActor> marker;
  std::vector<vtkSmartPointer<vtkBillboardTextActor3D>> captions;
  std::vector<cv::Vec2d> captionSizes;  // each caption's plate, display pixels (0: not measured)
  cv::Mat organized;  // the cloud as given (grid pixels), for picking
  bool paintMode = false, picking = false, picked = false;
  bool initialised = false;
  bool cameraSet = false;
  int points = 0, drawn = 0;
  double medianDepth = 1.0;  // where the camera orbits: the middle of the cloud
  // A big frame's cloud is built on a thread of its own; only the newest one given is shown.
  LatestJob builder;

  /// A cloud's VTK arrays, made from the organized points (on any thread).
  struct Built {
    vtkSmartPointer<vtkPoints> points;
    vtkSmartPointer<vtkUnsignedCharArray> rgb;
    vtkSmartPointer<vtkCellArray> verts;
    int valid = 0, drawn = 0, stride = 1;
    double medianDepth = -1;  // none without points
    cv::Mat organized;
  };
  static Built build(const cv::Mat& points, const cv::Mat& colours);
  /// Shows a built cloud (GUI thread).
  void install(Built& b, PointCloudView& view);
};

void setDefaultSurfaceFormatForVtk() {
  QSurfaceFormat f;
  f.setRenderableType(QSurfaceFormat::OpenGL);
  f.setVersion(3, 2);
  f.setProfile(QSurfaceFormat::CoreProfile);
  f.setDepthBufferSize(24);
  f.setStencilBufferSize(8);
  f.setAlphaBufferSize(8);
  f.setSamples(0);
  QSurfaceFormat::setDefaultFormat(f);
}

PointCloudView::PointCloudView(QWidget* parent) : QWidget(parent), d_(new Impl) {
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(200, 160);
  d_->gl = std::make_unique<RenderSurface>(this);
  QWidget* container = QWidget::createWindowContainer(d_->gl->window(), this);
  container->setFocusPolicy(Qt::StrongFocus);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(container);
  d_->window->SetOwnContext(false);
  d_->window->SetFrameBlitModeToNoBlit();
  d_->window->SetMultiSamples(0);
  d_->window->AddRenderer(d_->renderer);
  d_->window->SetInteractor(d_->interactor);
  d_->interactor->SetRenderWindow(d_->window);
  d_->interactor->EnableRenderOff();  // Qt decides when to paint
  d_->interactor->SetInteractorStyle(d_->style);
  d_->renderer->SetBackground(0.08, 0.09, 0.11);
  d_->renderer->SetBackground2(0.22, 0.24, 0.28);
  d_->renderer->GradientBackgroundOn();

  d_->mapper->SetInputData(d_->cloud);
  d_->mapper->SetScalarModeToUsePointData();
  d_->actor->SetMapper(d_->mapper);
  d_->actor->GetProperty()->SetPointSize(3);
  d_->actor->GetProperty()->SetLighting(false);
  d_->renderer->AddActor(d_->actor);

  d_->linesMapper->SetInputData(d_->lines);
  d_->linesMapper->SetScalarModeToUseCellData();
  d_->linesActor->SetMapper(d_->linesMapper);
  d_->linesActor->GetProperty()->SetLineWidth(2);
  d_->linesActor->GetProperty()->SetLighting(false);
  d_->renderer->AddActor(d_->linesActor);

  d_->markerSource->SetRadius(0.012);
  d_->markerSource->SetThetaResolution(16);
  d_->markerSource->SetPhiResolution(12);
  d_->markerMapper->SetInputConnection(d_->markerSource->GetOutputPort());
  d_->marker->SetMapper(d_->markerMapper);
  d_->marker->GetProperty()->SetColor(1.0, 0.15, 0.6);
  d_->marker->VisibilityOff();
  d_->renderer->AddActor(d_->marker);
}

PointCloudView::~PointCloudView() {
  // (A cloud being built is waited for by d_->builder, which drops its result.)
  // VTK releases its GL resources in the window's context.
  if (d_->initialised) {
    d_->gl->makeCurrent();
    d_->window->Finalize();
    d_->gl->doneCurrent();
  }
}

void PointCloudView::redraw() { d_->gl->redraw(); }

QWindow* PointCloudView::renderWindow() const { return d_->gl->window(); }

QImage PointCloudView::grabFramebuffer() {
  if (!d_->initialised) return QImage();
  d_->gl->makeCurrent();
  paintGL(d_->gl->framebuffer());
  QImage image = d_->gl->grab();
  d_->gl->doneCurrent();
  redraw();
  return image;
}

int PointCloudView::pointCount() const { return d_->points; }
int PointCloudView::drawnPointCount() const { return d_->drawn; }

int PointCloudView::drawStride(long pixels) {
  int s = 1;
  while (pixels > kDrawnPointBudget * static_cast<long>(s) * s) ++s;
  return s;
}

PointCloudView::Impl::Built PointCloudView::Impl::build(const cv::Mat& points, const cv::Mat& colours) {
  // Arrays sized once and written in place: at 640x480 the point-by-point inserts (and their
  // reallocations) kept the GUI thread 50-90 ms per cloud.
  const bool haveColours = colours.size() == points.size() && colours.type() == CV_8UC3;
  // Frames of many pixels draw every s-th row and column (drawStride): software OpenGL redrew a
  // 640x480 frame's 307k points in 80-120 ms on the GUI thread. Picking and painting still use
  // every pixel of the organized cloud.
  const int s = drawStride(static_cast<long>(points.rows) * points.cols);
  vtkIdType n = 0, valid = 0;
  for (int y = 0; y < points.rows; ++y) {
    const auto* p = points.ptr<cv::Vec3f>(y);
    for (int x = 0; x < points.cols; ++x)
      if (std::isfinite(p[x][2])) ++valid, n += (y % s == 0 && x % s == 0) ? 1 : 0;
  }
  Built b;
  b.points = vtkSmartPointer<vtkPoints>::New();
  vtkPoints* pts = b.points;
  pts->SetDataTypeToFloat();
  pts->SetNumberOfPoints(n);
  float* xyz = static_cast<vtkFloatArray*>(pts->GetData())->GetPointer(0);
  b.rgb = vtkSmartPointer<vtkUnsignedCharArray>::New();
  vtkUnsignedCharArray* rgb = b.rgb;
  rgb->SetNumberOfComponents(3);
  rgb->SetName("colour");
  rgb->SetNumberOfTuples(n);
  unsigned char* out = rgb->GetPointer(0);
  vtkNew<vtkIdTypeArray> offsets, connectivity;  // one vertex cell per point
  offsets->SetNumberOfValues(n + 1);
  connectivity->SetNumberOfValues(n);
  vtkIdType* off = offsets->GetPointer(0);
  vtkIdType* conn = connectivity->GetPointer(0);
  std::vector<float> z;
  z.reserve(static_cast<size_t>(n));
  vtkIdType i = 0;
  for (int y = 0; y < points.rows; y += s) {
    const auto* p = points.ptr<cv::Vec3f>(y);
    const auto* c = haveColours ? colours.ptr<cv::Vec3b>(y) : nullptr;
    for (int x = 0; x < points.cols; x += s) {
      if (!std::isfinite(p[x][2])) continue;
      xyz[3 * i] = p[x][0], xyz[3 * i + 1] = p[x][1], xyz[3 * i + 2] = p[x][2];
      out[3 * i] = c ? c[x][2] : 200, out[3 * i + 1] = c ? c[x][1] : 200, out[3 * i + 2] = c ? c[x][0] : 200;
      off[i] = i, conn[i] = i;
      z.push_back(p[x][2]);
      ++i;
    }
  }
  off[n] = n;
  b.verts = vtkSmartPointer<vtkCellArray>::New();
  b.verts->SetData(offsets, connectivity);
  b.valid = static_cast<int>(valid), b.drawn = static_cast<int>(n), b.stride = s;
  if (!z.empty()) {
    std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
    b.medianDepth = z[z.size() / 2];
  }
  return b;
}

void PointCloudView::Impl::install(Built& b, PointCloudView& view) {
  points = b.valid, drawn = b.drawn;
  // Points as wide as their spacing grew: at 3 pixels, every 2nd row left the background showing
  // through in lines where a real Kinect frame's wall is near the camera.
  actor->GetProperty()->SetPointSize(b.stride == 1 ? 3 : 2 * b.stride);
  organized = b.organized;
  if (b.medianDepth > 0) medianDepth = b.medianDepth;
  cloud->SetPoints(b.points);
  cloud->SetVerts(b.verts);
  cloud->GetPointData()->SetScalars(b.rgb);
  cloud->Modified();
  if (!cameraSet && points > 0) view.resetCamera();
  view.redraw();
}

void PointCloudView::setCloud(const cv::Mat& points, const cv::Mat& colours) {
  const bool organized = points.type() == CV_32FC3;
  if (static_cast<long long>(points.total()) <= kSynchronousCloudPixels) {
    d_->builder.cancel();  // a cloud still being built for an earlier call is dropped
    Impl::Built b = Impl::build(points, colours);
    b.organized = organized ? points.clone() : cv::Mat();
    d_->install(b, *this);
    return;
  }
  // Big frames (1280x720: 0.9 million pixels): the arrays are filled on a thread of the view's
  // own; the cloud before stays on screen (and answers picking) until they are ready.
  const cv::Mat p = organized ? points.clone() : cv::Mat(), c = colours.clone();  // the caller may reuse its matrices
  d_->builder.submit(
      [p, c] {
        Impl::Built b = Impl::build(p, c);
        b.organized = p;
        return b;
      },
      [this](Impl::Built& b) {
        d_->install(b, *this);
        Q_EMIT cloudReady();
      });
}

bool PointCloudView::cloudPending() const { return d_->builder.pending(); }

void PointCloudView::setLines(const std::vector<cv::Vec3f>& from, const std::vector<cv::Vec3f>& to,
                              const std::vector<cv::Vec3b>& colours) {
  // No lines before and none now (a frame without objects, while scrubbing): no render. At
  // 1280x720 it re-rendered the cloud before, 60-200 ms on software GL, while the new frame's
  // cloud was still being built.
  if ((from.empty() || to.empty()) && d_->lines->GetNumberOfPoints() == 0) return;
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> cells;
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetNumberOfComponents(3);
  std::vector<float> z;
  for (size_t i = 0; i < from.size() && i < to.size(); ++i) {
    const vtkIdType ids[2] = {pts->InsertNextPoint(from[i][0], from[i][1], from[i][2]),
                              pts->InsertNextPoint(to[i][0], to[i][1], to[i][2])};
    cells->InsertNextCell(2, ids);
    const cv::Vec3b c = i < colours.size() ? colours[i] : cv::Vec3b(255, 255, 255);
    const unsigned char v[3] = {c[2], c[1], c[0]};
    rgb->InsertNextTypedTuple(v);
    z.push_back(from[i][2]);
  }
  d_->lines->SetPoints(pts);
  d_->lines->SetLines(cells);
  d_->lines->GetCellData()->SetScalars(rgb);
  d_->lines->Modified();
  if (d_->points == 0 && !z.empty()) {
    std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
    d_->medianDepth = std::max(0.3f, z[z.size() / 2]);  // where resetCamera() will look
  }
  redraw();
}

void PointCloudView::setCaptions(const std::vector<cv::Vec3f>& at, const std::vector<QString>& texts,
                                 const std::vector<cv::Vec3b>& colours) {
  if ((at.empty() || texts.empty()) && d_->captions.empty()) return;  // none before, none now: no render
  for (auto& c : d_->captions) d_->renderer->RemoveActor(c);
  d_->captions.clear();
  d_->captionSizes.clear();
  vtkTextRenderer* measure = vtkTextRenderer::GetInstance();
  for (size_t i = 0; i < at.size() && i < texts.size(); ++i) {
    auto caption = vtkSmartPointer<vtkBillboardTextActor3D>::New();
    caption->SetInput(texts[i].toUtf8().constData());
    caption->SetPosition(at[i][0], at[i][1], at[i][2]);
    const cv::Vec3b c = i < colours.size() ? colours[i] : cv::Vec3b(255, 255, 255);
    vtkTextProperty* t = caption->GetTextProperty();
    // White on the tag's colour, as the 2D view draws it. The plate is opaque: a translucent
    // one comes out in other hues (the window's alpha channel takes part in the blend).
    t->SetFontSize(14);
    t->SetBold(true);
    t->SetColor(1, 1, 1);
    t->SetBackgroundColor(c[2] / 255.0, c[1] / 255.0, c[0] / 255.0);
    t->SetBackgroundOpacity(1.0);
    t->SetJustificationToCentered();
    t->SetVerticalJustificationToBottom();
    d_->renderer->AddActor(caption);
    d_->captions.push_back(caption);
    int box[4];  // measured once here, not at every render (keepCaptionsInView)
    const bool measured = measure && measure->GetBoundingBox(t, caption->GetInput(), box, d_->window->GetDPI());
    d_->captionSizes.push_back(measured ? cv::Vec2d(box[1] - box[0] + 1, box[3] - box[2] + 1) : cv::Vec2d(0, 0));
  }
  redraw();
}

int PointCloudView::captionCount() const { return static_cast<int>(d_->captions.size()); }

void PointCloudView::keepCaptionsInView() {
  // A caption is centred over its anchor; one whose anchor is in view but near an edge would be
  // cut there, so it is shifted (in display pixels) until its plate is whole. An anchor out of
  // view (behind the camera, or beside the view) keeps its caption where it is: pulling it into
  // view would point at nothing.
  if (d_->captions.empty()) return;
  const int* size = d_->window->GetSize();
  constexpr int kMargin = 3;
  for (size_t i = 0; i < d_->captions.size(); ++i) {
    vtkBillboardTextActor3D* c = d_->captions[i];
    c->SetDisplayOffset(0, 0);
    const double w = d_->captionSizes[i][0], h = d_->captionSizes[i][1];
    if (w <= 0) continue;
    const double* p = c->GetPosition();
    d_->renderer->SetWorldPoint(p[0], p[1], p[2], 1.0);
    d_->renderer->WorldToDisplay();
    const double* at = d_->renderer->GetDisplayPoint();  // x right, y up, z in [0, 1] when in front
    if (at[2] < 0 || at[2] > 1 || at[0] < 0 || at[0] >= size[0] || at[1] < 0 || at[1] >= size[1]) continue;
    double dx = 0, dy = 0;
    const double left = at[0] - w / 2, right = at[0] + w / 2;
    if (w + 2 * kMargin <= size[0]) {
      if (left < kMargin) dx = kMargin - left;
      else if (right > size[0] - kMargin) dx = size[0] - kMargin - right;
    }
    if (at[1] + h > size[1] - kMargin) dy = size[1] - kMargin - (at[1] + h);  // bottom-justified: it grows upwards
    c->SetDisplayOffset(static_cast<int>(std::lround(dx)), static_cast<int>(std::lround(dy)));
  }
}

void PointCloudView::setMarker(const cv::Vec3f& point) {
  if (!std::isfinite(point[2])) {
    if (!d_->marker->GetVisibility()) return;  // hidden already: no render
    d_->marker->VisibilityOff();
  } else {
    d_->markerSource->SetCenter(point[0], point[1], point[2]);
    d_->marker->VisibilityOn();
  }
  redraw();
}

void PointCloudView::orbit(double azimuthDeg, double elevationDeg) {
  vtkCamera* cam = d_->renderer->GetActiveCamera();
  cam->Azimuth(azimuthDeg);
  cam->Elevation(elevationDeg);
  cam->OrthogonalizeViewUp();
  d_->renderer->ResetCameraClippingRange();
  redraw();
}

void PointCloudView::fitAll() {
  d_->renderer->ResetCamera();
  d_->renderer->ResetCameraClippingRange();
  redraw();
}

void PointCloudView::resetCamera() {
  vtkCamera* cam = d_->renderer->GetActiveCamera();
  // The ToF frame: x right, y down, z forward. Look as the sensor does, from a little behind
  // it with about its field of view, and orbit about the middle of the cloud.
  cam->SetPosition(0, 0, -0.15);
  cam->SetFocalPoint(0, 0, d_->medianDepth);
  cam->SetViewUp(0, -1, 0);
  // 40 degrees, whatever the pane's shape: fitting a 640x480 cloud's width into the narrow pane
  // beside the Labels dock showed it whole but made its render (software GL, on the GUI thread)
  // 1.5-2x slower, 130-190 ms against 80-130 ms after each new frame (measured at load 3-4).
  cam->SetViewAngle(40);
  d_->renderer->ResetCameraClippingRange();
  d_->cameraSet = d_->points > 0;
  redraw();
}

void PointCloudView::initializeGL() {
  d_->window->SetMapped(true);
  d_->window->SetIsCurrent(true);
  d_->window->OpenGLInitContext();
  d_->window->SetReadyForRendering(true);
  d_->initialised = true;
  const qreal r = d_->gl->pixelRatio();
  const int w = static_cast<int>(width() * r), h = static_cast<int>(height() * r);
  d_->window->SetSize(w, h);
  d_->interactor->SetSize(w, h);
}

void PointCloudView::resizeGL(int w, int h) {
  const qreal r = d_->gl->pixelRatio();
  const int pw = static_cast<int>(w * r), ph = static_cast<int>(h * r);
  d_->window->SetSize(pw, ph);
  d_->interactor->SetSize(pw, ph);
  d_->interactor->ConfigureEvent();
}

void PointCloudView::paintGL(unsigned framebuffer) {
  if (!d_->initialised) return;
  vtkOpenGLState* state = d_->window->GetState();
  state->Reset();
  d_->window->SetIsCurrent(true);
  keepCaptionsInView();
  d_->window->Render();
  const int* size = d_->window->GetSize();
  state->PushFramebufferBindings();
  state->vtkglBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer);
  d_->window->BlitDisplayFramebuffer(0, 0, 0, size[0], size[1], 0, 0, size[0], size[1], GL_COLOR_BUFFER_BIT,
                                     GL_NEAREST);
  state->PopFramebufferBindings();
}

namespace {

/// World -> widget pixels (top-left origin) of the renderer's camera, for a widget of w x h.
struct ScreenProjection {
  double m[16];
  double w, h;
  ScreenProjection(vtkRenderer* renderer, double width, double height) : w(width), h(height) {
    vtkMatrix4x4* c = renderer->GetActiveCamera()->GetCompositeProjectionTransformMatrix(width / std::max(1.0, height), -1, 1);
    for (int i = 0; i < 16; ++i) m[i] = c->GetElement(i / 4, i % 4);
  }
  /// False behind the camera; `depth` grows away from it.
  bool operator()(const cv::Vec3f& p, double& x, double& y, double& depth) const {
    const double X = p[0], Y = p[1], Z = p[2];
    const double cw = m[12] * X + m[13] * Y + m[14] * Z + m[15];
    if (!(cw > 1e-9)) return false;
    const double nx = (m[0] * X + m[1] * Y + m[2] * Z + m[3]) / cw, ny = (m[4] * X + m[5] * Y + m[6] * Z + m[7]) / cw;
    x = 0.5 * (nx + 1) * w;
    y = 0.5 * (1 - ny) * h;
    depth = cw;
    return true;
  }
};

void forward(vtkGenericRenderWindowInteractor* iren, QWidget* w, const QPointF& pos, Qt::KeyboardModifiers mods,
             unsigned long event, int repeat = 0) {
  const qreal r = w->devicePixelRatioF();
  iren->SetEventInformationFlipY(static_cast<int>(pos.x() * r), static_cast<int>(pos.y() * r),
                                 (mods & Qt::ControlModifier) ? 1 : 0, (mods & Qt::ShiftModifier) ? 1 : 0, 0, repeat);
  iren->SetAltKey((mods & Qt::AltModifier) ? 1 : 0);
  iren->InvokeEvent(event, nullptr);
}

}  // namespace

void PointCloudView::setPaintMode(bool on) {
  d_->paintMode = on;
  d_->picking = false;
  d_->gl->setCursor(on ? Qt::CrossCursor : Qt::ArrowCursor);
}

bool PointCloudView::paintMode() const { return d_->paintMode; }

QPoint PointCloudView::pixelAt(const QPointF& pos, double radius) const {
  const cv::Mat& pts = d_->organized;
  if (pts.empty()) return QPoint(-1, -1);
  const ScreenProjection project(d_->renderer, width(), height());
  struct Candidate {
    int index;
    double x, y, depth, d2;
  };
  std::vector<Candidate> near;
  const double reach = radius + 3;  // a little wider, for the visibility test
  for (int i = 0; i < static_cast<int>(pts.total()); ++i) {
    const cv::Vec3f p = reinterpret_cast<const cv::Vec3f*>(pts.data)[i];
    double x, y, depth;
    if (!std::isfinite(p[2]) || !project(p, x, y, depth)) continue;
    const double d2 = (x - pos.x()) * (x - pos.x()) + (y - pos.y()) * (y - pos.y());
    if (d2 <= reach * reach) near.push_back({i, x, y, depth, d2});
  }
  int best = -1;
  for (size_t a = 0; a < near.size(); ++a) {
    const Candidate& c = near[a];
    if (c.d2 > radius * radius || (best >= 0 && c.d2 >= near[static_cast<size_t>(best)].d2)) continue;
    bool hidden = false;
    for (const Candidate& o : near)
      if ((o.x - c.x) * (o.x - c.x) + (o.y - c.y) * (o.y - c.y) <= 2.5 * 2.5 && o.depth < c.depth - std::max(0.02, 0.02 * c.depth)) {
        hidden = true;
        break;
      }
    if (!hidden) best = static_cast<int>(a);
  }
  if (best < 0) return QPoint(-1, -1);
  const int i = near[static_cast<size_t>(best)].index;
  return QPoint(i % pts.cols, i / pts.cols);
}

QPointF PointCloudView::widgetPositionOf(QPoint pixel) const {
  const cv::Mat& pts = d_->organized;
  if (pts.empty() || pixel.x() < 0 || pixel.y() < 0 || pixel.x() >= pts.cols || pixel.y() >= pts.rows) return QPointF(NAN, NAN);
  double x, y, depth;
  const cv::Vec3f p = pts.at<cv::Vec3f>(pixel.y(), pixel.x());
  if (!std::isfinite(p[2]) || !ScreenProjection(d_->renderer, width(), height())(p, x, y, depth)) return QPointF(NAN, NAN);
  return QPointF(x, y);
}

void PointCloudView::mousePressEvent(QMouseEvent* e) {
  if (d_->paintMode && e->button() == Qt::LeftButton && !(e->modifiers() & Qt::ControlModifier)) {
    d_->picking = true;
    d_->picked = false;
    const QPoint p = pixelAt(e->position());
    if (p.x() >= 0) {
      Q_EMIT pointPicked(p, true);
      d_->picked = true;
    }
    return;
  }
  unsigned long ev = 0;
  switch (e->button()) {
    case Qt::LeftButton: ev = vtkCommand::LeftButtonPressEvent; break;
    case Qt::MiddleButton: ev = vtkCommand::MiddleButtonPressEvent; break;
    case Qt::RightButton: ev = vtkCommand::RightButtonPressEvent; break;
    default: return;
  }
  forward(d_->interactor, this, e->position(), e->modifiers(), ev, e->type() == QEvent::MouseButtonDblClick ? 1 : 0);
  redraw();
}

void PointCloudView::mouseReleaseEvent(QMouseEvent* e) {
  if (d_->picking && e->button() == Qt::LeftButton) {
    d_->picking = false;
    if (d_->picked) Q_EMIT pickFinished();
    return;
  }
  unsigned long ev = 0;
  switch (e->button()) {
    case Qt::LeftButton: ev = vtkCommand::LeftButtonReleaseEvent; break;
    case Qt::MiddleButton: ev = vtkCommand::MiddleButtonReleaseEvent; break;
    case Qt::RightButton: ev = vtkCommand::RightButtonReleaseEvent; break;
    default: return;
  }
  forward(d_->interactor, this, e->position(), e->modifiers(), ev);
  redraw();
}

void PointCloudView::mouseMoveEvent(QMouseEvent* e) {
  if (d_->picking) {
    const QPoint p = pixelAt(e->position());
    if (p.x() >= 0) {
      Q_EMIT pointPicked(p, !d_->picked);
      d_->picked = true;
    }
    return;
  }
  forward(d_->interactor, this, e->position(), e->modifiers(), vtkCommand::MouseMoveEvent);
  if (e->buttons() != Qt::NoButton) redraw();
}

void PointCloudView::wheelEvent(QWheelEvent* e) {
  const int delta = e->angleDelta().y();
  if (delta == 0) return;
  forward(d_->interactor, this, e->position(), e->modifiers(),
          delta > 0 ? vtkCommand::MouseWheelForwardEvent : vtkCommand::MouseWheelBackwardEvent);
  redraw();
}

void PointCloudView::keyPressEvent(QKeyEvent* e) {
  if (e->key() == Qt::Key_R) {
    resetCamera();
    return;
  }
  QWidget::keyPressEvent(e);
}

}  // namespace tof::widgets
