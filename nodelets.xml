<library path="lib/libreflection_classifier_nodelets">
  <class name="reflection_classifier/ScipEmulator" type="reflection_classifier::ScipEmulatorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>SCIP 2.0 server ray-tracing a world with material physics; publishes ground truth.</description>
  </class>
  <class name="reflection_classifier/UrgDriver" type="reflection_classifier::UrgDriverNodelet"
         base_class_type="nodelet::Nodelet">
    <description>SCIP 2.0 driver for the Hokuyo UTM-30LX-EW: multi-echo distance and intensity.</description>
  </class>
  <class name="reflection_classifier/PreFilter" type="reflection_classifier::PreFilterNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Mirror Detector: per-scan reflective surface detection from the echoes.</description>
  </class>
  <class name="reflection_classifier/PostFilter" type="reflection_classifier::PostFilterNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Reflection Classifier: surfaces and materials over the scan history.</description>
  </class>
  <class name="reflection_classifier/TsdMapper" type="reflection_classifier::TsdMapperNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Truncated signed distance grid mapper with registration against the field.</description>
  </class>
</library>
