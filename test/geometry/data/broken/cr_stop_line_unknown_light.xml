<?xml version="1.0" ?>
<!-- lanelet 1's stop line refers to traffic light 6, which is not in the file -->
<commonRoad commonRoadVersion="2020a" timeStepSize="0.1" benchmarkID="TEST-1">
  <lanelet id="1">
    <leftBound><point><x>0</x><y>3.5</y></point><point><x>50</x><y>3.5</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>50</x><y>0</y></point></rightBound>
    <stopLine>
      <lineMarking>solid</lineMarking>
      <trafficLightRef ref="6"/>
    </stopLine>
  </lanelet>
</commonRoad>
