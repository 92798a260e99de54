<?xml version="1.0" ?>
<!-- traffic light 5 has a cycle element whose colour is not one CommonRoad knows -->
<commonRoad commonRoadVersion="2020a" timeStepSize="0.1" benchmarkID="TEST-1">
  <lanelet id="1">
    <leftBound><point><x>0</x><y>3.5</y></point><point><x>50</x><y>3.5</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>50</x><y>0</y></point></rightBound>
    <trafficLightRef ref="5"/>
  </lanelet>
  <trafficLight id="5">
    <cycle>
      <cycleElement><duration>100</duration><color>green</color></cycleElement>
      <cycleElement><duration>100</duration><color>blue</color></cycleElement>
    </cycle>
  </trafficLight>
</commonRoad>
