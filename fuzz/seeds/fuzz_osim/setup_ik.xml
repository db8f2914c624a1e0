<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
  <InverseKinematicsTool name="seed">
    <model_file>model.osim</model_file>
    <constraint_weight>Infinity</constraint_weight>
    <accuracy>1e-05</accuracy>
    <IKTaskSet>
      <objects>
        <IKMarkerTask name="RASI"><apply>true</apply><weight>10</weight></IKMarkerTask>
        <IKMarkerTask name="LASI"><apply>false</apply></IKMarkerTask>
        <IKCoordinateTask name="knee_angle_r"><weight>5</weight><value_type>manual_value</value_type><value>0.2</value></IKCoordinateTask>
      </objects>
    </IKTaskSet>
    <marker_file>walk.trc</marker_file>
    <time_range>0 1.5</time_range>
    <report_errors>false</report_errors>
  </InverseKinematicsTool>
</OpenSimDocument>
