<?xml version="1.0" ?>
<!-- Handmade CommonRoad 2020a road users of lanelets: 1 -> 2 -> 3 along x (y 0..3.5); 2 and 3
     are bidirectional for vehicles (userBidirectional), 1 is one-way (userOneWay vehicle);
     4 beside them (y 3.5..5) is a one-way bicycle lane by its users alone (laneletType urban);
     5 has no user elements at all (one-way for everybody, as before 2020a). -->
<commonRoad commonRoadVersion="2020a" timeStepSize="0.1" benchmarkID="ZAM_Users-1_1_T-1" author="arbiter" affiliation="arbiter tests" source="handmade" date="2026-12-15">
  <lanelet id="1">
    <leftBound><point><x>0</x><y>3.5</y></point><point><x>50</x><y>3.5</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>50</x><y>0</y></point></rightBound>
    <successor ref="2"/>
    <laneletType>urban</laneletType>
    <userOneWay>vehicle</userOneWay>
  </lanelet>
  <lanelet id="2">
    <leftBound><point><x>50</x><y>3.5</y></point><point><x>100</x><y>3.5</y></point></leftBound>
    <rightBound><point><x>50</x><y>0</y></point><point><x>100</x><y>0</y></point></rightBound>
    <predecessor ref="1"/>
    <successor ref="3"/>
    <laneletType>urban</laneletType>
    <userBidirectional>vehicle</userBidirectional>
    <userBidirectional>bicycle</userBidirectional>
  </lanelet>
  <lanelet id="3">
    <leftBound><point><x>100</x><y>3.5</y></point><point><x>150</x><y>3.5</y></point></leftBound>
    <rightBound><point><x>100</x><y>0</y></point><point><x>150</x><y>0</y></point></rightBound>
    <predecessor ref="2"/>
    <laneletType>urban</laneletType>
    <userBidirectional>car</userBidirectional>
  </lanelet>
  <lanelet id="4">
    <leftBound><point><x>0</x><y>5</y></point><point><x>50</x><y>5</y></point></leftBound>
    <rightBound><point><x>0</x><y>3.5</y></point><point><x>50</x><y>3.5</y></point></rightBound>
    <laneletType>urban</laneletType>
    <userOneWay>bicycle</userOneWay>
  </lanelet>
  <lanelet id="5">
    <leftBound><point><x>0</x><y>-1.5</y></point><point><x>50</x><y>-1.5</y></point></leftBound>
    <rightBound><point><x>0</x><y>-5</y></point><point><x>50</x><y>-5</y></point></rightBound>
    <laneletType>urban</laneletType>
  </lanelet>
</commonRoad>
