#include "surfaces_panel.h"

#include <std_srvs/Trigger.h>

#include <QDateTime>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>
#include <pluginlib/class_list_macros.hpp>

#include "reflection_classifier/postfilter.h"

namespace reflection_classifier {

namespace {

QTableWidgetItem* cell(const QString& text) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(item->flags() & ~Qt::ItemIsEditable);
  return item;
}

}  // namespace

QString localTime(const ros::Time& stamp) {
  return QDateTime::fromMSecsSinceEpoch(static_cast<qint64>(stamp.toNSec() / 1000000))
      .toString("yyyy-MM-dd HH:mm:ss");
}

SurfacesPanel::SurfacesPanel(QWidget* parent) : rviz::Panel(parent) {
  qRegisterMetaType<ReflectiveSurfaceArrayConstPtr>(
      "reflection_classifier::ReflectiveSurfaceArrayConstPtr");
  namespace_edit_ = new QLineEdit("postfilter");
  namespace_edit_->setToolTip("namespace of the post-filter's surfaces topic and trigger service");
  trigger_button_ = new QPushButton("Classify now");
  trigger_button_->setToolTip("calls <namespace>/trigger: a classification run over the history");
  status_label_ = new QLabel("no surfaces yet");
  table_ = new QTableWidget(0, 7);
  table_->setHorizontalHeaderLabels(
      {"id", "material", "confidence", "observations", "I2/I1", "reflection fit", "length (m)"});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->verticalHeader()->setVisible(false);

  auto* row = new QHBoxLayout;
  row->addWidget(new QLabel("Post-filter:"));
  row->addWidget(namespace_edit_);
  row->addWidget(trigger_button_);
  auto* layout = new QVBoxLayout;
  layout->addLayout(row);
  layout->addWidget(status_label_);
  layout->addWidget(table_);
  setLayout(layout);

  connect(trigger_button_, &QPushButton::clicked, this, &SurfacesPanel::triggerRun);
  connect(namespace_edit_, &QLineEdit::editingFinished, this, &SurfacesPanel::resubscribe);
  connect(this, &SurfacesPanel::surfacesReceived, this, &SurfacesPanel::showSurfaces,
          Qt::QueuedConnection);
}

void SurfacesPanel::onInitialize() { resubscribe(); }

void SurfacesPanel::resubscribe() {
  const std::string topic = namespace_edit_->text().toStdString() + "/surfaces";
  surfaces_sub_ = nh_.subscribe<ReflectiveSurfaceArray>(
      topic, 1,
      [this](const ReflectiveSurfaceArrayConstPtr& msg) { Q_EMIT surfacesReceived(msg); });
  status_label_->setText(QString("waiting for %1").arg(QString::fromStdString(topic)));
  Q_EMIT configChanged();
}

void SurfacesPanel::triggerRun() {
  const std::string service = namespace_edit_->text().toStdString() + "/trigger";
  std_srvs::Trigger trigger;
  // The post-filter answers at once and classifies in the background; the table follows.
  if (!ros::service::exists(service, false)) {
    status_label_->setText(QString("%1 is not available").arg(QString::fromStdString(service)));
    return;
  }
  if (!ros::service::call(service, trigger)) {
    status_label_->setText(QString("%1 failed").arg(QString::fromStdString(service)));
    return;
  }
  status_label_->setText(QString::fromStdString(trigger.response.message));
}

void SurfacesPanel::showSurfaces(const ReflectiveSurfaceArrayConstPtr& msg) {
  table_->setRowCount(static_cast<int>(msg->surfaces.size()));
  int row = 0;
  for (const ReflectiveSurface& s : msg->surfaces) {
    const double length = std::hypot(s.end.x - s.start.x, s.end.y - s.start.y);
    table_->setItem(row, 0, cell(QString::number(s.id)));
    table_->setItem(
        row, 1,
        cell(materialName(s.material <= ReflectiveSurface::METAL ? static_cast<Material>(s.material)
                                                                 : Material::kUnknown)));
    table_->setItem(row, 2, cell(QString::number(100.0 * s.confidence, 'f', 0) + " %"));
    table_->setItem(row, 3, cell(QString::number(s.observations)));
    table_->setItem(row, 4, cell(QString::number(s.intensity_factor, 'f', 2)));
    table_->setItem(row, 5, cell(QString::number(s.reflection_fit, 'f', 2)));
    table_->setItem(row, 6, cell(QString::number(length, 'f', 2)));
    ++row;
  }
  status_label_->setText(QString("%1 surfaces in %2, run of %3")
                             .arg(msg->surfaces.size())
                             .arg(QString::fromStdString(msg->header.frame_id))
                             .arg(localTime(msg->header.stamp)));
}

void SurfacesPanel::load(const rviz::Config& config) {
  rviz::Panel::load(config);
  QString ns;
  if (config.mapGetString("Namespace", &ns)) {
    namespace_edit_->setText(ns);
    resubscribe();
  }
}

void SurfacesPanel::save(rviz::Config config) const {
  rviz::Panel::save(config);
  config.mapSetValue("Namespace", namespace_edit_->text());
}

}  // namespace reflection_classifier

PLUGINLIB_EXPORT_CLASS(reflection_classifier::SurfacesPanel, rviz::Panel)
