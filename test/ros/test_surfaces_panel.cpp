// The Surfaces rviz panel, off screen, against a running post-filter without the pass-by
// trigger: pressing "Classify now" starts a run (the post-filter logs it as asked for by the
// service), and the table fills with the run's surfaces under the run's local date and time.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>

#include <QApplication>
#include <QDate>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <atomic>
#include <cstdlib>
#include <mutex>

#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "surfaces_panel.h"

namespace rc = reflection_classifier;

namespace {

// Runs Qt's events until `done` or `seconds` pass.
bool processUntil(const std::function<bool()>& done, double seconds) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (!done() && ros::WallTime::now() < end) {
    QApplication::processEvents(QEventLoop::AllEvents, 20);
    ros::WallDuration(0.01).sleep();
  }
  return done();
}

TEST(SurfacesPanel, TheButtonStartsARunAndTheTableShowsIt) {
  ros::NodeHandle nh;
  std::atomic<int> service_runs{0};
  ros::Subscriber log_sub =
      nh.subscribe<rosgraph_msgs::Log>("/rosout", 100, [&](const rosgraph_msgs::Log::ConstPtr& m) {
        if (m->msg.find("classification run (service)") != std::string::npos) ++service_runs;
      });
  std::mutex mutex;
  rc::ReflectiveSurfaceArray::ConstPtr latest;
  ros::Subscriber surfaces_sub = nh.subscribe<rc::ReflectiveSurfaceArray>(
      "postfilter/surfaces", 5, [&](const rc::ReflectiveSurfaceArray::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        latest = msg;
      });

  rc::SurfacesPanel panel;
  panel.onInitialize();
  QPushButton* button = panel.findChild<QPushButton*>();
  QLabel* status = nullptr;
  for (QLabel* label : panel.findChildren<QLabel*>())
    if (label->text().startsWith("waiting for")) status = label;
  QTableWidget* table = panel.findChild<QTableWidget*>();
  ASSERT_TRUE(button && status && table);
  EXPECT_EQ(button->text(), "Classify now");

  // The robot drives past the mirror (about 20 s of emulation at twice real time); without the
  // pass-by trigger nothing classifies until the button is pressed.
  ros::WallDuration(15.0).sleep();
  EXPECT_EQ(service_runs, 0);
  EXPECT_EQ(table->rowCount(), 0);
  button->click();
  EXPECT_EQ(status->text(), "classification run queued");
  ASSERT_TRUE(processUntil([&] { return table->rowCount() > 0; }, 20.0))
      << "no surfaces in the table; status: " << status->text().toStdString();
  ASSERT_TRUE(processUntil([&] { return service_runs > 0; }, 5.0)) << "no run logged";
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_TRUE(latest);
  const QString expected = rc::localTime(latest->header.stamp);
  std::printf("panel: %d rows, status '%s'\n", table->rowCount(),
              status->text().toStdString().c_str());
  EXPECT_TRUE(status->text().endsWith("run of " + expected)) << status->text().toStdString();
  EXPECT_EQ(table->item(0, 1)->text(), "MIRROR");
  // A local date and time of this year, not seconds since 1970.
  EXPECT_TRUE(expected.startsWith(QString::number(QDate::currentDate().year())));
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  setenv("QT_QPA_PLATFORM", "offscreen", 1);
  QApplication app(argc, argv);
  ros::init(argc, argv, "test_surfaces_panel");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  return result;
}
