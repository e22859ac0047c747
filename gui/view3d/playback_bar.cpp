// PlaybackBar: play / pause, a slider over the run's time, the speed (0.25x .. 4x of real time)
// and the time in s. Playing advances by the real time elapsed (QElapsedTimer) times the speed,
// about 60 times a second, and stops at the end.
#include <QComboBox>
#include <QElapsedTimer>
#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSlider>
#include <QStyle>
#include <QTimer>
#include <QToolButton>
#include <algorithm>
#include <cmath>

#include "gui/view3d/scene_view.hpp"

namespace camber::view3d {

namespace {
constexpr int kSteps = 10000;  // slider resolution over the run
constexpr double kSpeeds[] = {0.25, 0.5, 1.0, 2.0, 4.0};
}  // namespace

struct PlaybackBar::Impl {
  QToolButton* play = nullptr;
  QSlider* slider = nullptr;
  QComboBox* speed = nullptr;
  QLabel* label = nullptr;
  QTimer timer;
  QElapsedTimer clock;
  double t0 = 0.0, t1 = 0.0, t = 0.0, factor = 1.0;
  bool playing = false;

  int toSlider(double v) const {
    return t1 > t0 ? static_cast<int>(std::lround((v - t0) / (t1 - t0) * kSteps)) : 0;
  }
  double fromSlider(int k) const { return t0 + (t1 - t0) * k / kSteps; }
};

PlaybackBar::PlaybackBar(QWidget* parent) : QWidget(parent), d_(std::make_unique<Impl>()) {
  auto* h = new QHBoxLayout(this);
  h->setContentsMargins(0, 0, 0, 0);
  d_->play = new QToolButton(this);
  d_->play->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
  d_->play->setToolTip(tr("Play / pause"));
  d_->play->setObjectName("playButton");
  d_->slider = new QSlider(Qt::Horizontal, this);
  d_->slider->setRange(0, kSteps);
  d_->slider->setObjectName("timeSlider");
  d_->slider->setToolTip(tr("Time of the run [s]"));
  d_->speed = new QComboBox(this);
  d_->speed->setObjectName("speedBox");
  for (double s : kSpeeds) d_->speed->addItem(QString::fromLatin1("%1x").arg(s), s);
  d_->speed->setCurrentIndex(2);
  d_->speed->setToolTip(tr("Playback speed relative to real time"));
  d_->label = new QLabel(this);
  d_->label->setObjectName("timeLabel");
  d_->label->setMinimumWidth(fontMetrics().horizontalAdvance("00.000 s / 00.000 s") + 8);
  h->addWidget(d_->play);
  h->addWidget(d_->slider, 1);
  h->addWidget(d_->speed);
  h->addWidget(d_->label);
  d_->timer.setInterval(16);
  connect(&d_->timer, &QTimer::timeout, this, [this] { tick(); });
  connect(d_->play, &QToolButton::clicked, this, [this] { playing() ? pause() : play(); });
  connect(d_->slider, &QSlider::valueChanged, this, [this](int k) {
    d_->t = d_->fromSlider(k);
    showTime();
    emit timeChanged(d_->t);
  });
  connect(d_->speed, &QComboBox::currentIndexChanged, this, [this](int i) {
    if (i >= 0) d_->factor = d_->speed->itemData(i).toDouble();
  });
  setRange(0.0, 0.0);
}

PlaybackBar::~PlaybackBar() = default;

void PlaybackBar::setRange(double t0, double t1) {
  if (!std::isfinite(t0) || !std::isfinite(t1)) return;
  if (t1 < t0) std::swap(t0, t1);
  d_->t0 = t0;
  d_->t1 = t1;
  d_->slider->setEnabled(t1 > t0);
  d_->play->setEnabled(t1 > t0);
  if (!(t1 > t0)) pause();
  setTime(std::clamp(d_->t, t0, t1));
}

void PlaybackBar::setTime(double t) {
  if (!std::isfinite(t)) return;
  d_->t = std::clamp(t, d_->t0, d_->t1);
  {
    const QSignalBlocker block(d_->slider);
    d_->slider->setValue(d_->toSlider(d_->t));
  }
  showTime();
}

double PlaybackBar::time() const { return d_->t; }

void PlaybackBar::play() {
  if (!(d_->t1 > d_->t0)) return;
  if (d_->t >= d_->t1) setTime(d_->t0);  // from the start again
  d_->playing = true;
  d_->play->setIcon(style()->standardIcon(QStyle::SP_MediaPause));
  d_->clock.start();
  d_->timer.start();
}

void PlaybackBar::pause() {
  d_->playing = false;
  d_->timer.stop();
  d_->play->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
}

bool PlaybackBar::playing() const { return d_->playing; }

void PlaybackBar::setSpeed(double factor) {
  if (!std::isfinite(factor)) return;
  factor = std::clamp(factor, 0.25, 4.0);
  int best = 0;
  for (int i = 1; i < static_cast<int>(std::size(kSpeeds)); ++i)
    if (std::abs(std::log(kSpeeds[i] / factor)) < std::abs(std::log(kSpeeds[best] / factor))) best = i;
  {
    const QSignalBlocker block(d_->speed);
    d_->speed->setCurrentIndex(best);
  }
  d_->factor = factor;
}

double PlaybackBar::speed() const { return d_->factor; }

void PlaybackBar::tick() {
  if (!d_->playing) return;
  const double dt = 1e-3 * static_cast<double>(d_->clock.restart()) * d_->factor;
  const double t = std::min(d_->t + dt, d_->t1);
  setTime(t);
  emit timeChanged(d_->t);
  if (d_->t >= d_->t1) pause();
}

void PlaybackBar::showTime() {
  d_->label->setText(QString::fromLatin1("%1 s / %2 s").arg(d_->t, 0, 'f', 3).arg(d_->t1, 0, 'f', 3));
}

}  // namespace camber::view3d
