// rviz panel: a button that starts a post-filter classification run and a table of the
// surfaces it found (material, confidence, observations, evidence). Only translates between
// the post-filter's topic and service and Qt widgets.
#pragma once

#ifndef Q_MOC_RUN
#include <ros/ros.h>
#include <rviz/panel.h>

#include "reflection_classifier/ReflectiveSurfaceArray.h"
#endif

class QLabel;
class QString;
class QLineEdit;
class QPushButton;
class QTableWidget;

namespace reflection_classifier {

// A stamp as the local date and time the panel shows ("2026-12-17 21:04:05").
QString localTime(const ros::Time& stamp);

class SurfacesPanel : public rviz::Panel {
  Q_OBJECT

 public:
  explicit SurfacesPanel(QWidget* parent = nullptr);
  void onInitialize() override;
  void load(const rviz::Config& config) override;
  void save(rviz::Config config) const override;

 Q_SIGNALS:
  // Carries a message from the ROS callback to the Qt thread.
  void surfacesReceived(const reflection_classifier::ReflectiveSurfaceArrayConstPtr& msg);

 private Q_SLOTS:
  void triggerRun();
  void showSurfaces(const reflection_classifier::ReflectiveSurfaceArrayConstPtr& msg);
  void resubscribe();

 private:
  ros::NodeHandle nh_;
  ros::Subscriber surfaces_sub_;
  QLineEdit* namespace_edit_;  // where the post-filter's topics and service are
  QPushButton* trigger_button_;
  QLabel* status_label_;
  QTableWidget* table_;
};

}  // namespace reflection_classifier
