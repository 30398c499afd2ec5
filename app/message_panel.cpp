#include "message_panel.h"

#include <QApplication>
#include <QClipboard>
#include <QHBoxLayout>
#include <QKeySequence>
#include <QLabel>
#include <QListWidget>
#include <QPainter>
#include <QPushButton>
#include <QShortcut>
#include <QStyledItemDelegate>
#include <QVBoxLayout>
#include <algorithm>

namespace lidarmap::app {

namespace {

enum Role {
  kSeverityRole = Qt::UserRole + 1,
  kTimeRole,
  kSourceRole,
  kTextRole,
  kHintRole,
  kRepeatsRole,
  kKeyRole,
};

// A repeat is counted on the newest entry only, so that the list stays in the order things
// happened (lost, connected again, lost: three entries).
constexpr int kLookBack = 1;

QString severityName(MessageSeverity s) {
  switch (s) {
    case MessageSeverity::kError:
      return QObject::tr("error");
    case MessageSeverity::kWarning:
      return QObject::tr("warning");
    case MessageSeverity::kInfo:
      break;
  }
  return QObject::tr("info");
}

// Draws an entry: the severity icon, time and source on the first line with the message
// (wrapped), and the hint below it in a quieter colour, after an arrow.
class MessageDelegate : public QStyledItemDelegate {
 public:
  explicit MessageDelegate(QListWidget* view) : QStyledItemDelegate(view), view_(view) {}

  void paint(QPainter* p, const QStyleOptionViewItem& option,
             const QModelIndex& index) const override {
    p->save();
    const QRect r = option.rect;
    const bool selected = option.state & QStyle::State_Selected;
    const auto severity = static_cast<MessageSeverity>(index.data(kSeverityRole).toInt());
    QColor back = index.row() % 2 ? QColor(0x1f, 0x23, 0x29) : QColor(0x1a, 0x1d, 0x23);
    if (selected) back = QColor(0x2a, 0x4a, 0x6a);
    p->fillRect(r, back);
    // A stripe in the severity's colour on the left.
    p->fillRect(QRect(r.left(), r.top(), 3, r.height()), MessagePanel::severityColour(severity));
    const Layout l = layout(option, index, r.width());
    const QIcon icon = MessagePanel::severityIcon(severity);
    icon.paint(p, QRect(r.left() + kPad + 2, r.top() + kPad, kIcon, kIcon));
    QFont small = option.font;
    p->setFont(small);
    p->setPen(QColor(0x8d, 0x97, 0xa5));
    p->drawText(QRect(r.left() + l.time_x, r.top() + kPad, l.time_w, l.line), Qt::AlignLeft,
                l.time);
    QFont bold = option.font;
    bold.setBold(true);
    p->setFont(bold);
    p->setPen(MessagePanel::severityColour(severity).lighter(115));
    p->drawText(QRect(r.left() + l.source_x, r.top() + kPad, l.source_w, l.line), Qt::AlignLeft,
                l.source);
    p->setFont(option.font);
    p->setPen(QColor(0xe4, 0xe8, 0xee));
    p->drawText(QRect(r.left() + l.text_x, r.top() + kPad, l.text_w, l.text_h), Qt::TextWordWrap,
                l.text);
    if (!l.hint.isEmpty()) {
      QFont italic = option.font;
      italic.setItalic(true);
      p->setFont(italic);
      p->setPen(QColor(0x9f, 0xc8, 0xe8));
      p->drawText(QRect(r.left() + l.text_x, r.top() + kPad + l.text_h + kGap, l.text_w, l.hint_h),
                  Qt::TextWordWrap, l.hint);
    }
    p->setPen(QColor(0x15, 0x17, 0x1b));
    p->drawLine(r.bottomLeft(), r.bottomRight());
    p->restore();
  }

  QSize sizeHint(const QStyleOptionViewItem& option, const QModelIndex& index) const override {
    const int width = std::max(240, view_->viewport()->width());
    const Layout l = layout(option, index, width);
    return QSize(width, kPad * 2 + l.text_h + (l.hint.isEmpty() ? 0 : kGap + l.hint_h));
  }

 private:
  static constexpr int kPad = 5;
  static constexpr int kGap = 2;
  static constexpr int kIcon = 16;

  struct Layout {
    QString time, source, text, hint;
    int line = 0, time_x = 0, time_w = 0, source_x = 0, source_w = 0, text_x = 0, text_w = 0;
    int text_h = 0, hint_h = 0;
  };

  Layout layout(const QStyleOptionViewItem& option, const QModelIndex& index, int width) const {
    Layout l;
    const QFontMetrics fm(option.font);
    QFont bold = option.font;
    bold.setBold(true);
    const QFontMetrics bm(bold);
    QFont italic = option.font;
    italic.setItalic(true);
    const QFontMetrics im(italic);
    l.line = fm.height();
    l.time = index.data(kTimeRole).toDateTime().toString(QStringLiteral("HH:mm:ss"));
    l.source = index.data(kSourceRole).toString();
    l.text = index.data(kTextRole).toString();
    const int repeats = index.data(kRepeatsRole).toInt();
    if (repeats > 1) l.text += QStringLiteral("  (\u00d7%1)").arg(repeats);
    const QString hint = index.data(kHintRole).toString();
    if (!hint.isEmpty()) l.hint = QStringLiteral("\u2192 ") + hint;
    l.time_x = kPad + 2 + kIcon + kPad;
    l.time_w = fm.horizontalAdvance(QStringLiteral("00:00:00")) + 2;
    l.source_x = l.time_x + l.time_w + kPad;
    l.source_w = bm.horizontalAdvance(QStringLiteral("Recording")) + 4;  // the widest name
    l.source_w = std::max(l.source_w, bm.horizontalAdvance(l.source) + 2);
    l.text_x = l.source_x + l.source_w + kPad;
    l.text_w = std::max(80, width - l.text_x - kPad);
    const QRect bound(0, 0, l.text_w, 100000);
    l.text_h = std::max(l.line, fm.boundingRect(bound, Qt::TextWordWrap, l.text).height());
    if (!l.hint.isEmpty()) l.hint_h = im.boundingRect(bound, Qt::TextWordWrap, l.hint).height();
    return l;
  }

  QListWidget* view_;
};

}  // namespace

QColor MessagePanel::severityColour(MessageSeverity severity) {
  switch (severity) {
    case MessageSeverity::kError:
      return QColor(0xe0, 0x5d, 0x5d);  // the status bar's error red
    case MessageSeverity::kWarning:
      return QColor(0xe0, 0xa8, 0x3c);  // its amber
    case MessageSeverity::kInfo:
      break;
  }
  return QColor(0x5c, 0xb0, 0xf0);  // the theme's link blue
}

QIcon MessagePanel::severityIcon(MessageSeverity severity) {
  QIcon icon;
  for (int size : {16, 24, 32}) {
    QPixmap pm(size, size);
    pm.fill(Qt::transparent);
    QPainter p(&pm);
    p.setRenderHint(QPainter::Antialiasing);
    const QColor c = severityColour(severity);
    const double s = size;
    p.setPen(Qt::NoPen);
    p.setBrush(c);
    if (severity == MessageSeverity::kWarning) {
      QPolygonF tri;
      tri << QPointF(s / 2, s * 0.06) << QPointF(s * 0.96, s * 0.92) << QPointF(s * 0.04, s * 0.92);
      p.drawPolygon(tri);
    } else {
      p.drawEllipse(QRectF(s * 0.06, s * 0.06, s * 0.88, s * 0.88));
    }
    // "!" for errors and warnings, "i" for information, in the dark base colour.
    p.setBrush(QColor(0x1a, 0x1d, 0x23));
    const double w = s * 0.13;
    if (severity == MessageSeverity::kInfo) {
      p.drawEllipse(QRectF(s / 2 - w * 0.6, s * 0.22, w * 1.2, w * 1.2));
      p.drawRoundedRect(QRectF(s / 2 - w / 2, s * 0.42, w, s * 0.36), w / 3, w / 3);
    } else {
      const double top = severity == MessageSeverity::kWarning ? 0.32 : 0.22;
      p.drawRoundedRect(QRectF(s / 2 - w / 2, s * top, w, s * (0.62 - top)), w / 3, w / 3);
      p.drawEllipse(QRectF(s / 2 - w * 0.6, s * 0.68, w * 1.2, w * 1.2));
    }
    p.end();
    icon.addPixmap(pm);
  }
  return icon;
}

MessagePanel::MessagePanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->setSpacing(4);
  auto* bar = new QHBoxLayout;
  summary_ = new QLabel(this);
  summary_->setObjectName(QStringLiteral("messageSummary"));
  summary_->setWordWrap(true);  // the empty-list text must not set the dock's minimum width
  bar->addWidget(summary_, 1);
  copy_button_ = new QPushButton(tr("Copy"), this);
  copy_button_->setObjectName(QStringLiteral("copyMessages"));
  copy_button_->setToolTip(tr("Copy the selected messages (or all) as text (Ctrl+C)"));
  bar->addWidget(copy_button_);
  clear_button_ = new QPushButton(tr("Clear"), this);
  clear_button_->setObjectName(QStringLiteral("clearMessages"));
  clear_button_->setToolTip(tr("Remove all messages"));
  bar->addWidget(clear_button_);
  layout->addLayout(bar);

  list_ = new QListWidget(this);
  list_->setObjectName(QStringLiteral("messageList"));
  list_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  list_->setResizeMode(QListView::Adjust);
  list_->setUniformItemSizes(false);
  list_->setWordWrap(true);
  list_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  list_->setVerticalScrollMode(QAbstractItemView::ScrollPerPixel);
  list_->setItemDelegate(new MessageDelegate(list_));
  layout->addWidget(list_, 1);

  auto* copy_key = new QShortcut(QKeySequence::Copy, list_);
  copy_key->setContext(Qt::WidgetShortcut);
  connect(copy_key, &QShortcut::activated, this, &MessagePanel::copy);
  connect(copy_button_, &QPushButton::clicked, this, &MessagePanel::copy);
  connect(clear_button_, &QPushButton::clicked, this, &MessagePanel::clear);
  updateSummary();
}

bool MessagePanel::post(MessageSeverity severity, const QString& source, const QString& text,
                        const QString& hint, const QString& key) {
  const QString k = key.isEmpty() ? text : key;
  const QString h = hint.isEmpty() ? hintFor(source, text) : hint;
  const QDateTime now = QDateTime::currentDateTime();
  bool is_new = true;
  for (int row = list_->count() - 1; row >= 0 && row >= list_->count() - kLookBack; --row) {
    QListWidgetItem* item = list_->item(row);
    if (item->data(kSeverityRole).toInt() == static_cast<int>(severity) &&
        item->data(kSourceRole).toString() == source && item->data(kKeyRole).toString() == k) {
      item->setData(kTimeRole, now);
      item->setData(kTextRole, text);
      item->setData(kHintRole, h);
      item->setData(kRepeatsRole, item->data(kRepeatsRole).toInt() + 1);
      is_new = false;
      break;
    }
  }
  if (is_new) {
    auto* item = new QListWidgetItem;
    item->setData(kSeverityRole, static_cast<int>(severity));
    item->setData(kTimeRole, now);
    item->setData(kSourceRole, source);
    item->setData(kTextRole, text);
    item->setData(kHintRole, h);
    item->setData(kRepeatsRole, 1);
    item->setData(kKeyRole, k);
    item->setToolTip(h.isEmpty() ? text : text + QStringLiteral("\n\n") + h);
    list_->addItem(item);
    while (list_->count() > kMaxEntries) delete list_->takeItem(0);
    list_->scrollToBottom();
    if (severity == MessageSeverity::kError) ++unseen_errors_;
    if (severity == MessageSeverity::kWarning) ++unseen_warnings_;
    if (severity != MessageSeverity::kInfo) emit unseenChanged(unseen_errors_, unseen_warnings_);
  }
  updateSummary();
  emit posted(severity, is_new);
  return is_new;
}

int MessagePanel::count() const { return list_->count(); }

MessageEntry MessagePanel::entry(int row) const {
  MessageEntry e;
  const QListWidgetItem* item = list_->item(row);
  if (!item) return e;
  e.time = item->data(kTimeRole).toDateTime();
  e.severity = static_cast<MessageSeverity>(item->data(kSeverityRole).toInt());
  e.source = item->data(kSourceRole).toString();
  e.text = item->data(kTextRole).toString();
  e.hint = item->data(kHintRole).toString();
  e.repeats = item->data(kRepeatsRole).toInt();
  return e;
}

QString MessagePanel::text(bool selected_only) const {
  const bool some = selected_only && !list_->selectedItems().isEmpty();
  QString out;
  for (int row = 0; row < list_->count(); ++row) {
    if (some && !list_->item(row)->isSelected()) continue;
    const MessageEntry e = entry(row);
    out += QStringLiteral("%1 [%2] %3: %4")
               .arg(e.time.toString(Qt::ISODate), severityName(e.severity), e.source, e.text);
    if (e.repeats > 1) out += QStringLiteral(" (\u00d7%1)").arg(e.repeats);
    out += QLatin1Char('\n');
    if (!e.hint.isEmpty()) out += QStringLiteral("    What to do: %1\n").arg(e.hint);
  }
  return out;
}

void MessagePanel::clear() {
  list_->clear();
  markSeen();
  updateSummary();
}

void MessagePanel::copy() {
  if (QClipboard* c = QApplication::clipboard()) c->setText(text(true));
}

void MessagePanel::markSeen() {
  if (unseen_errors_ == 0 && unseen_warnings_ == 0) return;
  unseen_errors_ = unseen_warnings_ = 0;
  emit unseenChanged(0, 0);
}

void MessagePanel::updateSummary() {
  int errors = 0, warnings = 0;
  for (int row = 0; row < list_->count(); ++row) {
    const auto s = static_cast<MessageSeverity>(list_->item(row)->data(kSeverityRole).toInt());
    errors += s == MessageSeverity::kError;
    warnings += s == MessageSeverity::kWarning;
  }
  if (list_->count() == 0) {
    summary_->setText(
        tr("No messages. Errors from the sensor, files and mapping appear here "
           "with what to do about them."));
  } else {
    const auto counted = [](int n, const QString& one, const QString& many) {
      return n == 1 ? one : many.arg(n);
    };
    summary_->setText(counted(list_->count(), tr("1 message"), tr("%1 messages")) +
                      QStringLiteral(" \u00b7 ") + counted(errors, tr("1 error"), tr("%1 errors")) +
                      QStringLiteral(" \u00b7 ") +
                      counted(warnings, tr("1 warning"), tr("%1 warnings")));
  }
  summary_->setStyleSheet(QStringLiteral("color: #9aa5b4;"));
  copy_button_->setEnabled(list_->count() > 0);
  clear_button_->setEnabled(list_->count() > 0);
}

}  // namespace lidarmap::app
