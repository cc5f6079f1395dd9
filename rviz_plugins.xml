<library path="lib/libreflection_classifier_rviz">
  <class name="reflection_classifier/Surfaces" type="reflection_classifier::SurfacesPanel"
         base_class_type="rviz::Panel">
    <description>Starts a post-filter classification run; lists the surfaces found with
      material, confidence, observations and evidence.</description>
  </class>
</library>
