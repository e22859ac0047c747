#include "gui/app/maneuver_form.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <QComboBox>
#include <QDoubleValidator>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QScrollArea>
#include <QVBoxLayout>
#include <nlohmann/json.hpp>

#include "gui/app/project_controller.hpp"

namespace camber::gui {

struct ManeuverForm::Spec {
  const char* group;
  const char* pointer;  // in the maneuver document
  const char* label;
  const char* unit;
  const char* kind;     // "" every kind, else "step_steer" or "speed_bumps"
  const char* tooltip;
  const char* placeholder;  // optional members: what applies when the field is empty
  bool integer = false;
  bool text = false;  // a string member (the name)
};

namespace {
using Spec = ManeuverForm::Spec;
}  // namespace

static const ManeuverForm::Spec kSpecs[] = {
    {"Run", "/name", "Name", "", "", "The maneuver's name (run labels, results)", "", false, true},
    {"Run", "/speed", "Speed", "m/s", "", "Target forward speed: the run starts from steady straight running at it",
     "", false, false},
    {"Run", "/t_end", "End time", "s", "", "End of the run (> 0)", "", false, false},
    {"Run", "/dt_out", "Output interval", "s", "", "Interval of the recorded channels", "default 0.01 s", false,
     false},
    {"Steering input (ISO 7401 step steer)", "/steering/t0", "Start time", "s", "step_steer",
     "Start of the steering ramp, inside [0, t_end)", "", false, false},
    {"Steering input (ISO 7401 step steer)", "/steering/rate", "Ramp rate", "rad/s", "step_steer",
     "Rate of the steering actuator (pitman arm) ramp (> 0)", "", false, false},
    {"Steering input (ISO 7401 step steer)", "/steering/amplitude", "Amplitude", "rad", "step_steer",
     "Final actuator (pitman arm) angle, positive steers left (not 0)", "", false, false},
    {"Handling objective window", "/transient/t0", "Transient start", "s", "step_steer",
     "Start of the interval of the handling objective ψh = −∫ a_y dt", "", false, false},
    {"Handling objective window", "/transient/t1", "Transient end", "s", "step_steer",
     "End of the interval of the handling objective (≤ t_end)", "", false, false},
    {"Speed bumps", "/bumps/first_x", "First bump at", "m", "speed_bumps",
     "Ground x of the first bump's start (the front axle is at x = 0 at t = 0)", "", false, false},
    {"Speed bumps", "/bumps/spacing", "Spacing", "m", "speed_bumps",
     "Distance between the starts of successive bumps (> length)", "", false, false},
    {"Speed bumps", "/bumps/count", "Number of pairs", "", "speed_bumps",
     "Bump pairs: each bump spans the road, so both wheels of an axle reach it together", "", true, false},
    {"Speed bumps", "/bumps/length", "Length", "m", "speed_bumps", "Bump length along x (1 − cos profile)", "",
     false, false},
    {"Speed bumps", "/bumps/height", "Height", "m", "speed_bumps", "Bump height", "", false, false},
    {"Road", "/road/mu", "Friction scale", "", "",
     "Friction relative to the tire file's test surface (1: as measured)", "default 1", false, false},
    {"Integrator", "/integrator/rtol", "Relative tolerance", "", "", "CVODES relative tolerance",
     "default 1e-7", false, false},
    {"Integrator", "/integrator/atol", "Absolute tolerance", "", "",
     "CVODES absolute tolerance (states in m, rad, m/s, rad/s)", "default 1e-9", false, false},
    {"Integrator", "/integrator/max_step", "Maximum step", "s", "", "Largest integrator step (empty: no limit)",
     "no limit", false, false},
};

namespace {
bool optionalMember(const Spec& s) { return s.placeholder[0] != '\0'; }

QString formatValue(const nlohmann::json& v) {
  if (v.is_string()) return QString::fromStdString(v.get<std::string>());
  if (v.is_number_integer()) return QString::number(v.get<long long>());
  if (v.is_number()) return QString::number(v.get<double>(), 'g', 10);
  if (v.is_null()) return {};
  return QString::fromStdString(v.dump());
}
}  // namespace

ManeuverForm::ManeuverForm(ProjectController* controller, QWidget* parent)
    : QWidget(parent), controller_(controller), selector_(new QComboBox(this)), kind_(new QLabel(this)),
      fieldsHost_(new QWidget), fieldsLayout_(new QVBoxLayout(fieldsHost_)), error_(new QLabel(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* top = new QHBoxLayout;
  auto* label = new QLabel(tr("&Maneuver:"), this);
  label->setBuddy(selector_);
  top->addWidget(label);
  top->addWidget(selector_, 1);
  layout->addLayout(top);
  kind_->setWordWrap(true);
  kind_->setStyleSheet("QLabel { color: #505050; }");
  layout->addWidget(kind_);
  auto* scroll = new QScrollArea(this);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  fieldsLayout_->setContentsMargins(0, 0, 0, 0);
  scroll->setWidget(fieldsHost_);
  layout->addWidget(scroll, 1);
  error_->setWordWrap(true);
  error_->setStyleSheet("QLabel { color: #b00020; }");
  error_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  error_->hide();
  layout->addWidget(error_);
  selector_->setToolTip(tr("The maneuver of the project shown in the form (F5 runs it)"));
  connect(selector_, &QComboBox::currentIndexChanged, this, [this](int i) {
    if (rebuilding_) return;
    rebuildFields();
    emit currentManeuverChanged(i);
  });
  connect(controller_, &ProjectController::documentReplaced, this, [this] {
    rebuildSelector();
    rebuildFields();
  });
  connect(controller_, &ProjectController::documentChanged, this, [this] {
    rebuildSelector();  // names may have changed
    refreshValues();
  });
  rebuildSelector();
  rebuildFields();
}

int ManeuverForm::currentManeuver() const { return controller_->hasDocument() ? selector_->currentIndex() : -1; }

void ManeuverForm::setCurrentManeuver(int index) { selector_->setCurrentIndex(index); }

void ManeuverForm::rebuildSelector() {
  rebuilding_ = true;
  const int current = selector_->currentIndex();
  QStringList names;
  if (controller_->hasDocument()) {
    const auto& d = controller_->document();
    for (size_t i = 0; i < d.maneuverCount(); ++i) {
      QString name, kind;
      try {
        name = QString::fromStdString(d.maneuverName(i));
        kind = QString::fromStdString(d.maneuverKind(i));
      } catch (const std::exception& e) {
        name = tr("maneuver %1 (unreadable)").arg(i + 1);
      }
      names << QString("%1. %2").arg(i + 1).arg(name);
    }
  }
  bool same = names.size() == selector_->count();
  for (int i = 0; same && i < names.size(); ++i) same = selector_->itemText(i) == names[i];
  if (!same) {
    selector_->clear();
    selector_->addItems(names);
    selector_->setCurrentIndex(current >= 0 && current < names.size() ? current : (names.isEmpty() ? -1 : 0));
  }
  rebuilding_ = false;
}

void ManeuverForm::rebuildFields() {
  rebuilding_ = true;
  fields_.clear();
  // Remove the old groups (deleteLater: a field may be emitting editingFinished right now).
  while (QLayoutItem* item = fieldsLayout_->takeAt(0)) {
    if (QWidget* w = item->widget()) {
      w->hide();
      w->deleteLater();
    }
    delete item;
  }
  shownKind_.clear();
  const int i = currentManeuver();
  if (i < 0) {
    kind_->setText(controller_->hasDocument() ? tr("The project has no maneuver.") : tr("No project is open."));
    rebuilding_ = false;
    return;
  }
  try {
    shownKind_ = QString::fromStdString(controller_->document().maneuverKind(size_t(i)));
  } catch (const std::exception& e) {
    kind_->setText(QString::fromStdString(e.what()));
    rebuilding_ = false;
    return;
  }
  const QString kindText = shownKind_ == "step_steer"    ? tr("Step steer (ISO 7401): handling objective ψh [m/s]")
                           : shownKind_ == "speed_bumps" ? tr("Speed bumps: comfort objective ψc [m/s^1.5]")
                                                         : tr("Straight running");
  kind_->setText(kindText);
  QString group;
  QFormLayout* form = nullptr;
  int labelWidth = 0;
  for (const Spec& s : kSpecs) labelWidth = std::max(labelWidth, fontMetrics().horizontalAdvance(tr(s.label)) + 8);
  for (const Spec& s : kSpecs) {
    if (s.kind[0] && shownKind_ != s.kind) continue;
    if (group != s.group) {
      group = s.group;
      auto* box = new QGroupBox(tr(s.group), fieldsHost_);
      form = new QFormLayout(box);
      form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
      fieldsLayout_->addWidget(box);
    }
    auto* row = new QWidget;
    auto* h = new QHBoxLayout(row);
    h->setContentsMargins(0, 0, 0, 0);
    auto* edit = new QLineEdit(row);
    edit->setObjectName(QString("field:%1").arg(s.pointer));
    if (!s.text) edit->setAlignment(Qt::AlignRight);
    if (optionalMember(s)) edit->setPlaceholderText(tr(s.placeholder));
    const QString unit = s.unit[0] ? QString(s.unit) : QString();
    QString tip = tr(s.tooltip);
    if (!unit.isEmpty()) tip += QString(" [%1]").arg(unit);
    edit->setToolTip(tip);
    h->addWidget(edit, 1);
    auto* note = new QLabel(row);
    if (!s.text) {  // numbers: the unit, then a conversion for the eye (km/h, degrees)
      auto* unitLabel = new QLabel(unit.isEmpty() ? QString() : unit, row);
      unitLabel->setMinimumWidth(QFontMetrics(unitLabel->font()).horizontalAdvance("rad/s") + 4);
      unitLabel->setToolTip(tip);
      h->addWidget(unitLabel);
      note->setStyleSheet("QLabel { color: #606060; }");
      note->setMinimumWidth(QFontMetrics(note->font()).horizontalAdvance("= 888.8 km/h"));
      h->addWidget(note);
    } else {
      note->hide();
    }
    auto* rowLabel = new QLabel(tr(s.label));
    rowLabel->setMinimumWidth(labelWidth);  // the fields of every group line up
    rowLabel->setToolTip(tip);
    form->addRow(rowLabel, row);
    fields_.push_back(Field{&s, edit, note});
    const Spec* spec = &s;
    connect(edit, &QLineEdit::editingFinished, this, [this, spec, edit] {
      if (rebuilding_) return;
      commit(*spec, edit->text());
    });
    connect(edit, &QLineEdit::textEdited, this, [this, spec, note](const QString& t) { note->setText(noteFor(*spec, t)); });
  }
  fieldsLayout_->addStretch(1);
  rebuilding_ = false;
  refreshValues();
}

void ManeuverForm::refreshValues() {
  const int i = currentManeuver();
  if (i < 0) {
    if (!fields_.empty()) rebuildFields();
    return;
  }
  nlohmann::json m;
  try {
    m = controller_->document().maneuver(size_t(i));
    if (QString::fromStdString(controller_->document().maneuverKind(size_t(i))) != shownKind_) {
      rebuildFields();
      return;
    }
  } catch (const std::exception& e) {
    showError(QString::fromStdString(e.what()));
    return;
  }
  rebuilding_ = true;
  for (Field& f : fields_) {
    const nlohmann::json::json_pointer p(f.spec->pointer);
    const QString text = m.contains(p) ? formatValue(m[p]) : QString();
    if (f.edit->text() != text) f.edit->setText(text);
    f.note->setText(noteFor(*f.spec, text));
  }
  rebuilding_ = false;
  error_->hide();
  error_->clear();
}

QString ManeuverForm::noteFor(const Spec& spec, const QString& text) const {
  bool ok = false;
  const double v = text.toDouble(&ok);
  if (!ok) return {};
  const std::string p = spec.pointer;
  if (p == "/speed") return QString("= %1 km/h").arg(v * 3.6, 0, 'f', 1);
  if (p == "/steering/amplitude") return QString("= %1°").arg(v * 180.0 / std::numbers::pi, 0, 'f', 2);
  if (p == "/steering/rate") return QString("= %1°/s").arg(v * 180.0 / std::numbers::pi, 0, 'f', 1);
  return {};
}

QStringList ManeuverForm::fieldPointers() const {
  QStringList out;
  for (const Field& f : fields_) out << f.spec->pointer;
  return out;
}

QString ManeuverForm::fieldText(const QString& pointer) const {
  for (const Field& f : fields_)
    if (pointer == f.spec->pointer) return f.edit->text();
  return {};
}

QString ManeuverForm::fieldUnit(const QString& pointer) const {
  for (const Field& f : fields_)
    if (pointer == f.spec->pointer) return f.spec->unit;
  return {};
}

bool ManeuverForm::setField(const QString& pointer, const QString& text) {
  for (Field& f : fields_) {
    if (pointer != f.spec->pointer) continue;
    f.edit->setText(text);
    return commit(*f.spec, text);
  }
  showError(tr("the form has no field %1 for this maneuver").arg(pointer));
  return false;
}

QString ManeuverForm::errorText() const { return error_->text(); }

void ManeuverForm::showError(const QString& message) {
  error_->setText(message);
  error_->show();
  emit editRejected(message);
}

bool ManeuverForm::commit(const Spec& spec, const QString& rawText) {
  const int i = currentManeuver();
  if (i < 0) return false;
  const QString text = rawText.trimmed();
  nlohmann::json m;
  try {
    m = controller_->document().maneuver(size_t(i));
  } catch (const std::exception& e) {
    showError(QString::fromStdString(e.what()));
    return false;
  }
  const nlohmann::json::json_pointer p(spec.pointer);
  const QString unit = spec.unit[0] ? QString(spec.unit) : QString();
  QString what;
  const QString name = QString::fromStdString(m.value("name", std::string("maneuver")));
  if (text.isEmpty() && (optionalMember(spec))) {
    if (!m.contains(p)) return true;
    m[p.parent_pointer()].erase(p.back());
    if (m[p.parent_pointer()].empty() && !p.parent_pointer().empty()) {
      const auto pp = p.parent_pointer();
      m[pp.parent_pointer()].erase(pp.back());
    }
    what = tr("%1: %2 back to the default").arg(name, tr(spec.label).toLower());
  } else if (spec.text) {
    if (text.isEmpty()) {
      showError(tr("%1: the name must not be empty").arg(name));
      refreshValues();
      return false;
    }
    if (m.contains(p) && m[p] == text.toStdString()) return true;
    m[p] = text.toStdString();
    what = tr("maneuver name \"%1\"").arg(text);
  } else {
    bool ok = false;
    const double v = text.toDouble(&ok);
    if (!ok || !std::isfinite(v)) {
      showError(tr("%1: \"%2\" is not a number (use a dot for decimals, e.g. 1.5 or 1e-6)%3")
                    .arg(tr(spec.label), text, unit.isEmpty() ? QString() : QString(" [%1]").arg(unit)));
      refreshValues();
      return false;
    }
    if (spec.integer) {
      if (v != std::floor(v)) {
        showError(tr("%1: expected a whole number, not %2").arg(tr(spec.label), text));
        refreshValues();
        return false;
      }
      m[p] = static_cast<long long>(v);
    } else {
      m[p] = v;
    }
    what = QString("%1: %2 = %3").arg(name, tr(spec.label).toLower(), withUnit(v, unit));
  }
  QString error;
  if (!controller_->setManeuver(size_t(i), m, what, &error)) {
    refreshValues();
    showError(error);
    return false;
  }
  return true;
}

}  // namespace camber::gui
