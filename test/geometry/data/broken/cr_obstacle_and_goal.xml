<?xml version="1.0" ?>
<!-- dynamic obstacle 7 has no shape; planning problem 8 aims at lanelet 5, which does not exist -->
<commonRoad commonRoadVersion="2020a" timeStepSize="0.1" benchmarkID="TEST-5">
  <lanelet id="1">
    <leftBound><point><x>0</x><y>3.5</y></point><point><x>50</x><y>3.5</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>50</x><y>0</y></point></rightBound>
  </lanelet>
  <dynamicObstacle id="7">
    <type>car</type>
    <initialState>
      <position><point><x>1</x><y>1</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>5</exact></velocity>
    </initialState>
  </dynamicObstacle>
  <planningProblem id="8">
    <initialState>
      <position><point><x>1</x><y>1</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>5</exact></velocity>
    </initialState>
    <goalState><position><lanelet ref="5"/></position></goalState>
  </planningProblem>
</commonRoad>
