#pragma once

#include <QMetaType>
#include <QString>
#include <QWidget>
#include <memory>

#include "sensor/lms100_client.h"

Q_DECLARE_METATYPE(lidarmap::sensor::DeviceSettings)

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QGroupBox;
class QLabel;
class QPushButton;
class QSpinBox;

namespace lidarmap::app {

// The Sensor dock's contents, what SOPAS ET is used for on an LMS100: the device's identity
// (name, serial number, firmware), its status (STlms state, contamination, temperature, the
// delivered against the configured scan rate, dropped scans) and its configuration (scan
// frequency, angular resolution, start/stop angle in the device frame, the device mean filter,
// RSSI output) with Apply and Save to device. It only shows and asks: the window forwards
// applyRequested to the worker and the worker's answers back (setSensorStatus, showApplyResult),
// so it never waits for the device. The form is checked before anything is sent: only
// combinations the LMS100 accepts (sensor::validateScanConfig) can be applied.
class SensorPanel : public QWidget {
  Q_OBJECT

 public:
  explicit SensorPanel(QWidget* parent = nullptr);

  // The client's status (null: the source is not a configurable LMS100). While the user has
  // not edited the form, the form follows the configuration read back from the device.
  void setSensorStatus(std::shared_ptr<const sensor::ClientStatus> status);
  // Enables the panel, or disables it with `hint` saying why (e.g. the source is a recording).
  void setAvailable(bool available, const QString& hint = {});
  bool available() const { return available_; }
  // The worker's answer to the last applyRequested.
  void showApplyResult(bool ok, const QString& message, bool saved);

  // What the form asks for, as device settings (scan configuration, mean filter, RSSI).
  sensor::DeviceSettings formSettings() const;
  // "" when the form is a configuration the LMS100 accepts, else why not.
  QString validationMessage() const;
  // Apply: emits applyRequested with the form's settings when they are valid and the panel is
  // available; returns whether it did.
  bool apply();
  // Save to device: asks for confirmation (unless turned off), then applies the form and writes
  // it to the device's EEPROM. Returns whether the request was sent.
  bool saveToDevice();
  // Tests turn the confirmation dialog off.
  void setConfirmSave(bool on) { confirm_save_ = on; }
  // The texts the user reads.
  QString identityText() const;
  QString statusText() const;
  QString messageText() const;
  bool applyPending() const { return pending_; }

 signals:
  void applyRequested(const lidarmap::sensor::DeviceSettings& settings);

 private:
  // False (and says why in the message line) unless a change may be sent now: a device is
  // available and streaming, no change is pending, and the form is valid.
  bool readyToSend();
  void formEdited();
  void loadForm(const sensor::ClientStatus& status);
  void updateButtons();
  void setMessage(const QString& text, const QString& colour);

  QLabel* hint_label_ = nullptr;
  QGroupBox* identity_box_ = nullptr;
  QGroupBox* status_box_ = nullptr;
  QGroupBox* config_box_ = nullptr;
  QLabel* name_label_ = nullptr;
  QLabel* serial_label_ = nullptr;
  QLabel* firmware_label_ = nullptr;
  QLabel* state_label_ = nullptr;
  QLabel* contamination_label_ = nullptr;
  QLabel* temperature_label_ = nullptr;
  QLabel* rate_label_ = nullptr;
  QLabel* dropped_label_ = nullptr;
  QComboBox* frequency_box_ = nullptr;
  QComboBox* resolution_box_ = nullptr;
  QDoubleSpinBox* start_spin_ = nullptr;
  QDoubleSpinBox* stop_spin_ = nullptr;
  QLabel* beams_label_ = nullptr;
  QCheckBox* mean_box_ = nullptr;
  QSpinBox* mean_spin_ = nullptr;
  QCheckBox* rssi_box_ = nullptr;
  QLabel* validation_label_ = nullptr;
  QPushButton* apply_button_ = nullptr;
  QPushButton* save_button_ = nullptr;
  QLabel* message_label_ = nullptr;

  std::shared_ptr<const sensor::ClientStatus> status_;
  bool available_ = false;
  bool edited_ = false;   // the user changed the form since it last followed the device
  bool loading_ = false;  // loadForm is filling the controls
  bool pending_ = false;  // an apply was sent and not yet answered
  bool confirm_save_ = true;
};

}  // namespace lidarmap::app
