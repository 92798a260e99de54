<?xml version="1.0" ?>
<!-- Handmade CommonRoad 2018b scenario with set-based states, as real 2018b files have them
     (DEU_A9-3_1_T-1.xml and others): obstacle 10's initial position is a rectangle (centre
     30,1.75; 2 x 1 m), its orientation an interval [-0.1, 0.1] and its velocity [18, 22]; its
     first recorded state has a circle of radius 0.5 around 32,1.75, its second a triangle
     (31,1)-(35,1)-(33,4) whose centroid is 33,2, its third two rectangles; obstacle 11 is
     exact. The planning problem's initial state is exact, as CommonRoad requires. -->
<commonRoad commonRoadVersion="2018b" timeStepSize="0.1" benchmarkID="ZAM_SetBased-1_1_T-1" author="arbiter" affiliation="arbiter tests" source="handmade" date="2026-12-15">
  <lanelet id="1">
    <leftBound><point><x>0</x><y>3.5</y></point><point><x>200</x><y>3.5</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>200</x><y>0</y></point></rightBound>
    <speedLimit>30</speedLimit>
  </lanelet>
  <obstacle id="10">
    <role>dynamic</role>
    <type>car</type>
    <shape><rectangle><length>4.5</length><width>1.8</width></rectangle></shape>
    <initialState>
      <position>
        <rectangle><length>2.0</length><width>1.0</width><orientation>0.0</orientation><center><x>30</x><y>1.75</y></center></rectangle>
      </position>
      <orientation><intervalStart>-0.1</intervalStart><intervalEnd>0.1</intervalEnd></orientation>
      <time><exact>0</exact></time>
      <velocity><intervalStart>18</intervalStart><intervalEnd>22</intervalEnd></velocity>
    </initialState>
    <trajectory>
      <state>
        <position><circle><radius>0.5</radius><center><x>32</x><y>1.75</y></center></circle></position>
        <orientation><exact>0.0</exact></orientation>
        <time><exact>1</exact></time>
        <velocity><exact>20</exact></velocity>
      </state>
      <state>
        <position><polygon><point><x>31</x><y>1</y></point><point><x>35</x><y>1</y></point><point><x>33</x><y>4</y></point></polygon></position>
        <orientation><exact>0.0</exact></orientation>
        <time><exact>2</exact></time>
        <velocity><exact>20</exact></velocity>
      </state>
      <state>
        <position>
          <rectangle><length>2.0</length><width>1.0</width><orientation>0.0</orientation><center><x>35</x><y>1.75</y></center></rectangle>
          <rectangle><length>2.0</length><width>1.0</width><orientation>0.0</orientation><center><x>37</x><y>1.75</y></center></rectangle>
        </position>
        <orientation><exact>0.0</exact></orientation>
        <time><exact>3</exact></time>
        <velocity><exact>20</exact></velocity>
      </state>
    </trajectory>
  </obstacle>
  <obstacle id="11">
    <role>static</role>
    <type>parkedVehicle</type>
    <shape><rectangle><length>4.0</length><width>1.8</width></rectangle></shape>
    <initialState>
      <position><point><x>150</x><y>1.75</y></point></position>
      <orientation><exact>0.0</exact></orientation>
      <time><exact>0</exact></time>
    </initialState>
  </obstacle>
  <planningProblem id="100">
    <initialState>
      <position><point><x>5</x><y>1.75</y></point></position>
      <orientation><exact>0.0</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>15</exact></velocity>
      <yawRate><exact>0</exact></yawRate>
      <slipAngle><exact>0</exact></slipAngle>
    </initialState>
    <goalState>
      <position><lanelet ref="1"/></position>
      <time><intervalStart>50</intervalStart><intervalEnd>80</intervalEnd></time>
    </goalState>
  </planningProblem>
</commonRoad>
