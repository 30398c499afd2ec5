#include "sensor_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QTextDocumentFragment>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

namespace lidarmap::app {

namespace {

// Device angles are sent in 1/10000 degree.
int32_t toDeviceAngle(double deg) { return static_cast<int32_t>(std::lround(deg * 10000.0)); }

QLabel* valueLabel(const char* name, QWidget* parent) {
  auto* l = new QLabel(QStringLiteral("\u2014"), parent);
  l->setObjectName(QString::fromLatin1(name));
  l->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return l;
}

const QString kOk = QStringLiteral("#38e0a0");
const QString kWarn = QStringLiteral("#e0a83c");
const QString kBad = QStringLiteral("#e05d5d");
const QString kMuted = QStringLiteral("#9aa5b4");

QString coloured(const QString& text, const QString& colour) {
  return QStringLiteral("<span style=\"color:%1\">%2</span>").arg(colour, text.toHtmlEscaped());
}

}  // namespace

SensorPanel::SensorPanel(QWidget* parent) : QWidget(parent) {
  static const int settings_type = qRegisterMetaType<sensor::DeviceSettings>(
      "lidarmap::sensor::DeviceSettings");
  (void)settings_type;
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(8, 6, 8, 6);

  hint_label_ = new QLabel(this);
  hint_label_->setObjectName(QStringLiteral("sensorHint"));
  hint_label_->setWordWrap(true);
  hint_label_->setStyleSheet(QStringLiteral("color: %1;").arg(kWarn));
  layout->addWidget(hint_label_);

  identity_box_ = new QGroupBox(tr("Device"), this);
  auto* idf = new QFormLayout(identity_box_);
  name_label_ = valueLabel("sensorName", identity_box_);
  serial_label_ = valueLabel("sensorSerial", identity_box_);
  firmware_label_ = valueLabel("sensorFirmware", identity_box_);
  idf->addRow(tr("Name"), name_label_);
  idf->addRow(tr("Serial number"), serial_label_);
  idf->addRow(tr("Firmware"), firmware_label_);
  layout->addWidget(identity_box_);

  status_box_ = new QGroupBox(tr("Status"), this);
  auto* stf = new QFormLayout(status_box_);
  state_label_ = valueLabel("sensorState", status_box_);
  state_label_->setToolTip(tr("The device state as STlms reports it (7 = measurement)"));
  state_label_->setWordWrap(true);
  contamination_label_ = valueLabel("sensorContamination", status_box_);
  contamination_label_->setToolTip(
      tr("The status word of the scan telegrams: error, contamination warning or error of the "
         "front screen"));
  temperature_label_ = valueLabel("sensorTemperature", status_box_);
  rate_label_ = valueLabel("sensorRate", status_box_);
  rate_label_->setToolTip(
      tr("Scans per second delivered, against what the configuration gives (the scan "
         "frequency divided by the device mean filter's N)"));
  dropped_label_ = valueLabel("sensorDropped", status_box_);

  stf->addRow(tr("State"), state_label_);
  stf->addRow(tr("Front screen"), contamination_label_);
  stf->addRow(tr("Temperature"), temperature_label_);
  stf->addRow(tr("Scan rate"), rate_label_);
  stf->addRow(tr("Dropped"), dropped_label_);
  layout->addWidget(status_box_);

  config_box_ = new QGroupBox(tr("Configuration"), this);
  auto* cf = new QFormLayout(config_box_);
  frequency_box_ = new QComboBox(config_box_);
  frequency_box_->setObjectName(QStringLiteral("sensorFrequency"));
  frequency_box_->addItem(tr("25 Hz"), 2500);
  frequency_box_->addItem(tr("50 Hz"), 5000);
  resolution_box_ = new QComboBox(config_box_);
  resolution_box_->setObjectName(QStringLiteral("sensorResolution"));
  resolution_box_->addItem(QStringLiteral("0.25\u00b0"), 2500);
  resolution_box_->addItem(QStringLiteral("0.5\u00b0"), 5000);
  resolution_box_->setToolTip(tr("0.25\u00b0 needs 25 Hz; 50 Hz runs at 0.5\u00b0"));
  const auto angle_spin = [this](const char* name, double value) {
    auto* s = new QDoubleSpinBox(config_box_);
    s->setObjectName(QString::fromLatin1(name));
    s->setRange(-45.0, 225.0);
    s->setDecimals(2);
    s->setSingleStep(0.5);
    s->setSuffix(QStringLiteral("\u00b0"));
    s->setValue(value);
    s->setToolTip(tr("Device frame: \u221245\u00b0..225\u00b0, 90\u00b0 straight ahead"));
    return s;
  };
  start_spin_ = angle_spin("sensorStartAngle", -45.0);
  stop_spin_ = angle_spin("sensorStopAngle", 225.0);
  beams_label_ = new QLabel(config_box_);
  beams_label_->setObjectName(QStringLiteral("sensorBeams"));
  beams_label_->setStyleSheet(QStringLiteral("color: %1;").arg(kMuted));
  auto* mean_row = new QWidget(config_box_);
  auto* mean_layout = new QHBoxLayout(mean_row);
  mean_layout->setContentsMargins(0, 0, 0, 0);
  mean_box_ = new QCheckBox(tr("on, N ="), mean_row);
  mean_box_->setObjectName(QStringLiteral("sensorMeanFilter"));
  mean_spin_ = new QSpinBox(mean_row);
  mean_spin_->setObjectName(QStringLiteral("sensorMeanScans"));
  mean_spin_->setRange(2, 100);
  mean_spin_->setToolTip(tr("Scans averaged per beam (2..100); the output rate drops by N"));
  mean_layout->addWidget(mean_box_);
  mean_layout->addWidget(mean_spin_);
  mean_layout->addStretch(1);
  rssi_box_ = new QCheckBox(tr("send the RSSI (remission) channel"), config_box_);
  rssi_box_->setObjectName(QStringLiteral("sensorRssi"));
  cf->addRow(tr("Frequency"), frequency_box_);
  cf->addRow(tr("Resolution"), resolution_box_);
  cf->addRow(tr("Start angle"), start_spin_);
  cf->addRow(tr("Stop angle"), stop_spin_);
  cf->addRow(QString(), beams_label_);
  cf->addRow(tr("Mean filter"), mean_row);
  cf->addRow(tr("RSSI"), rssi_box_);
  validation_label_ = new QLabel(config_box_);
  validation_label_->setObjectName(QStringLiteral("sensorValidation"));
  validation_label_->setWordWrap(true);
  validation_label_->setStyleSheet(QStringLiteral("color: %1;").arg(kBad));
  cf->addRow(validation_label_);
  layout->addWidget(config_box_);

  auto* buttons = new QHBoxLayout;
  apply_button_ = new QPushButton(tr("&Apply"), this);
  apply_button_->setObjectName(QStringLiteral("sensorApply"));
  save_button_ = new QPushButton(tr("Save to device\u2026"), this);
  save_button_->setObjectName(QStringLiteral("sensorSave"));
  save_button_->setToolTip(
      tr("Send the configuration and write it to the device's EEPROM (kept at power-off)"));
  buttons->addWidget(apply_button_);
  buttons->addWidget(save_button_);
  buttons->addStretch(1);
  layout->addLayout(buttons);

  auto* settle = new QLabel(
      tr("After a change of frequency or resolution the LMS100 needs time to settle (up to "
         "about 30 s) before it measures again; scans resume by themselves."),
      this);
  settle->setObjectName(QStringLiteral("sensorSettleNote"));
  settle->setWordWrap(true);
  settle->setStyleSheet(QStringLiteral("color: %1;").arg(kMuted));
  layout->addWidget(settle);
  message_label_ = new QLabel(this);
  message_label_->setObjectName(QStringLiteral("sensorMessage"));
  message_label_->setWordWrap(true);
  layout->addWidget(message_label_);
  layout->addStretch(1);

  const auto edited = [this] { formEdited(); };
  connect(frequency_box_, QOverload<int>::of(&QComboBox::currentIndexChanged), this, edited);
  connect(resolution_box_, QOverload<int>::of(&QComboBox::currentIndexChanged), this, edited);
  connect(start_spin_, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, edited);
  connect(stop_spin_, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, edited);
  connect(mean_box_, &QCheckBox::toggled, this, edited);
  connect(mean_spin_, QOverload<int>::of(&QSpinBox::valueChanged), this, edited);
  connect(rssi_box_, &QCheckBox::toggled, this, edited);
  connect(apply_button_, &QPushButton::clicked, this, [this] { apply(); });
  connect(save_button_, &QPushButton::clicked, this, [this] { saveToDevice(); });

  frequency_box_->setCurrentIndex(1);
  resolution_box_->setCurrentIndex(1);
  edited_ = false;
  setAvailable(false, tr("Connect to an LMS100 or the built-in emulator to see and change its "
                         "configuration."));
}

sensor::DeviceSettings SensorPanel::formSettings() const {
  sensor::DeviceSettings s;
  sensor::DeviceScanConfig c;
  c.frequency = frequency_box_->currentData().toUInt();
  c.resolution = resolution_box_->currentData().toUInt();
  c.start_angle = toDeviceAngle(start_spin_->value());
  c.stop_angle = toDeviceAngle(stop_spin_->value());
  s.scan = c;
  sensor::MeanFilterConfig m;
  m.enabled = mean_box_->isChecked();
  m.scans = static_cast<uint32_t>(mean_spin_->value());
  s.mean_filter = m;
  s.rssi = rssi_box_->isChecked();
  return s;
}

QString SensorPanel::validationMessage() const {
  const sensor::DeviceSettings s = formSettings();
  const sensor::SetScanConfigError e = sensor::validateScanConfig(*s.scan);
  switch (e) {
    case sensor::SetScanConfigError::kOk:
      break;
    case sensor::SetScanConfigError::kInvalidFrequencyAndResolution:
      if (s.scan->frequency == 5000 && s.scan->resolution == 2500)
        return tr("The LMS100 measures at 0.25\u00b0 only at 25 Hz: choose 25 Hz or 0.5\u00b0.");
      return tr("Invalid combination of frequency and resolution.");
    case sensor::SetScanConfigError::kInvalidScanArea:
      return tr("The start angle must be below the stop angle, within \u221245\u00b0..225\u00b0.");
    default:
      return QString::fromStdString(sensor::describe(e));
  }
  // The angles are sent as they are; each must fall on the resolution's grid from -45 deg so
  // that beams land where the device measures.
  const int32_t step = static_cast<int32_t>(s.scan->resolution);
  if ((s.scan->start_angle + 450000) % step != 0 || (s.scan->stop_angle + 450000) % step != 0)
    return tr("Start and stop angle must be multiples of the resolution (%1\u00b0) from "
              "\u221245\u00b0.")
        .arg(s.scan->resolutionDeg());
  // The device sends one averaged scan per N; the client takes a silence of over a second
  // (ClientOptions::silence_timeout) for a lost link, so keep at least two scans a second.
  const uint32_t max_n = s.scan->frequency / 200;
  if (s.mean_filter->enabled && s.mean_filter->scans > max_n)
    return tr("With N = %1 at %2 Hz a scan comes only every %3 s, which LidarMap would take for "
              "a lost link: use N ≤ %4.")
        .arg(s.mean_filter->scans)
        .arg(s.scan->frequencyHz())
        .arg(s.mean_filter->scans / s.scan->frequencyHz(), 0, 'g', 2)
        .arg(max_n);
  return {};
}

bool SensorPanel::readyToSend() {
  if (!available_ || pending_) return false;
  if (!status_ || status_->state != sensor::ClientState::kStreaming) {
    setMessage(tr("Not sent: the device is not streaming yet."), kWarn);
    return false;
  }
  const QString why = validationMessage();
  if (!why.isEmpty()) {
    setMessage(tr("Not sent: %1").arg(why), kBad);
    return false;
  }
  return true;
}

bool SensorPanel::apply() {
  if (!readyToSend()) return false;
  pending_ = true;
  setMessage(tr("Applying\u2026 the scanner pauses while it is reconfigured."), kWarn);
  updateButtons();
  emit applyRequested(formSettings());
  return true;
}

bool SensorPanel::saveToDevice() {
  if (!readyToSend()) return false;
  const sensor::DeviceSettings s = formSettings();
  if (confirm_save_) {
    const auto answer = QMessageBox::question(
        this, tr("Save to device"),
        tr("Write this configuration to the scanner's EEPROM?\n\n%1, mean filter %2, RSSI %3\n\n"
           "The device starts with it after every power-up, also without LidarMap.")
            .arg(QString::fromStdString(s.scan->describe()),
                 s.mean_filter->enabled ? tr("N = %1").arg(s.mean_filter->scans) : tr("off"),
                 *s.rssi ? tr("on") : tr("off")),
        QMessageBox::Save | QMessageBox::Cancel, QMessageBox::Cancel);
    if (answer != QMessageBox::Save) return false;
  }
  sensor::DeviceSettings save = s;
  save.save_to_eeprom = true;
  pending_ = true;
  setMessage(tr("Applying and saving to the device\u2026"), kWarn);
  updateButtons();
  emit applyRequested(save);
  return true;
}

void SensorPanel::showApplyResult(bool ok, const QString& message, bool /*saved*/) {
  pending_ = false;
  if (ok) {
    edited_ = false;  // follow the device again: the status sent after the apply shows it
    setMessage(message, kOk);
  } else {
    setMessage(tr("The device did not take the change: %1").arg(message), kBad);
  }
  updateButtons();
}

void SensorPanel::setAvailable(bool available, const QString& hint) {
  available_ = available;
  hint_label_->setText(hint);
  hint_label_->setVisible(!available && !hint.isEmpty());
  identity_box_->setEnabled(available);
  status_box_->setEnabled(available);
  config_box_->setEnabled(available);
  if (!available) {
    pending_ = false;
    status_.reset();
    for (QLabel* l : {name_label_, serial_label_, firmware_label_, state_label_,
                      contamination_label_, temperature_label_, rate_label_, dropped_label_}) {
      l->setText(QStringLiteral("\u2014"));
    }
  }
  updateButtons();
}

void SensorPanel::setSensorStatus(std::shared_ptr<const sensor::ClientStatus> status) {
  status_ = std::move(status);
  if (!status_) return;
  const sensor::ClientStatus& c = *status_;
  if (c.ident) {
    name_label_->setText(QString::fromStdString(c.ident->name));
    firmware_label_->setText(QString::fromStdString(c.ident->version));
  }
  if (c.serial_number) {
    serial_label_->setText(QStringLiteral("%1 (0x%2)")
                               .arg(*c.serial_number)
                               .arg(*c.serial_number, 0, 16)
                               .toUpper()
                               .replace(QStringLiteral("0X"), QStringLiteral("0x")));
  }
  QString state = QString::fromLatin1(sensor::toString(c.state));
  if (c.device_status) {
    state = tr("%1 (client: %2)")
                .arg(QString::fromStdString(sensor::describe(c.device_status->state)), state);
  }
  const bool streaming = c.state == sensor::ClientState::kStreaming;
  state_label_->setText(coloured(state, streaming ? kOk : kWarn));
  state_label_->setToolTip(QString::fromStdString(c.message));
  if (!c.serial_number) {
    contamination_label_->setText(QStringLiteral("\u2014"));
  } else if (c.telegram_status == 0) {
    contamination_label_->setText(coloured(tr("clean"), kOk));
  } else {
    QStringList parts;
    if (c.telegram_status & 1) parts << tr("device error");
    if (c.telegram_status & 2) parts << tr("contamination warning");
    if (c.telegram_status & 4) parts << tr("contamination error");
    if (c.telegram_status & ~7u) parts << tr("status 0x%1").arg(c.telegram_status, 0, 16);
    contamination_label_->setText(coloured(parts.join(QStringLiteral(", ")),
                                           (c.telegram_status & 5) ? kBad : kWarn));
  }
  if (c.device_status) {
    temperature_label_->setText(c.device_status->temperature_out_of_range
                                    ? coloured(tr("out of range"), kBad)
                                    : coloured(tr("within range"), kOk));
  }
  const double n = c.mean_filter.enabled ? std::max<uint32_t>(1, c.mean_filter.scans) : 1;
  const double configured = c.config.frequencyHz() / n;
  const bool short_of = streaming && c.scan_rate_hz > 0 && c.scan_rate_hz < 0.9 * configured;
  rate_label_->setText(coloured(
      tr("%1 of %2 scans/s").arg(c.scan_rate_hz, 0, 'f', 1).arg(configured, 0, 'g', 4),
      short_of ? kWarn : kOk));
  const uint64_t dropped = c.dropped + c.queue_overflows;
  dropped_label_->setText(coloured(
      tr("%1 \u00b7 %2 rejected").arg(dropped).arg(c.rejected), dropped > 0 ? kWarn : kOk));
  dropped_label_->setToolTip(
      tr("Scans that never reached LidarMap: %1 telegram counter gaps and %2 scans the client's "
         "queue discarded; %3 telegrams could not be decoded; %4 reconnects")
          .arg(c.dropped)
          .arg(c.queue_overflows)
          .arg(c.rejected)
          .arg(c.reconnects));
  if (!edited_ && !pending_ && c.config.frequency != 0) loadForm(c);
  updateButtons();
}

void SensorPanel::loadForm(const sensor::ClientStatus& c) {
  loading_ = true;
  const int f = frequency_box_->findData(c.config.frequency);
  if (f >= 0) frequency_box_->setCurrentIndex(f);
  const int r = resolution_box_->findData(c.config.resolution);
  if (r >= 0) resolution_box_->setCurrentIndex(r);
  start_spin_->setValue(c.config.startDeg());
  stop_spin_->setValue(c.config.stopDeg());
  mean_box_->setChecked(c.mean_filter.enabled);
  mean_spin_->setValue(static_cast<int>(c.mean_filter.scans));
  rssi_box_->setChecked(c.rssi);
  loading_ = false;
  edited_ = false;
  formEdited();
  edited_ = false;
}

void SensorPanel::formEdited() {
  if (loading_) return;
  edited_ = true;
  mean_spin_->setEnabled(mean_box_->isChecked());
  const QString why = validationMessage();
  validation_label_->setText(why);
  validation_label_->setVisible(!why.isEmpty());
  const sensor::DeviceSettings s = formSettings();
  if (why.isEmpty()) {
    const double n = s.mean_filter->enabled ? s.mean_filter->scans : 1;
    beams_label_->setText(tr("%1 beams per scan, %2 scans/s")
                              .arg(s.scan->beamCount())
                              .arg(s.scan->frequencyHz() / n, 0, 'g', 4));
  }
  beams_label_->setVisible(why.isEmpty());
  updateButtons();
}

void SensorPanel::updateButtons() {
  // The client applies changes between scans of a running stream: not while it connects.
  const bool streaming = status_ && status_->state == sensor::ClientState::kStreaming;
  const bool ok = available_ && !pending_ && streaming && validationMessage().isEmpty();
  apply_button_->setEnabled(ok);
  save_button_->setEnabled(ok);
  const QString why = !available_   ? QString()
                      : !streaming  ? tr("Wait until the device streams scans")
                      : QString();
  apply_button_->setToolTip(why.isEmpty() ? tr("Send the configuration to the device (it is "
                                               "lost at power-off)")
                                          : why);
}

void SensorPanel::setMessage(const QString& text, const QString& colour) {
  message_label_->setText(text);
  message_label_->setStyleSheet(QStringLiteral("color: %1;").arg(colour));
}

QString SensorPanel::identityText() const {
  return name_label_->text() + QStringLiteral(" \u00b7 ") + serial_label_->text() +
         QStringLiteral(" \u00b7 ") + firmware_label_->text();
}

QString SensorPanel::statusText() const {
  QStringList parts;
  for (QLabel* l : {state_label_, contamination_label_, temperature_label_, rate_label_,
                    dropped_label_}) {
    parts << QTextDocumentFragment::fromHtml(l->text()).toPlainText();
  }
  return parts.join(QStringLiteral(" \u00b7 "));
}

QString SensorPanel::messageText() const { return message_label_->text(); }

}  // namespace lidarmap::app
