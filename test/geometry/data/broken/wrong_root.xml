<?xml version='1.0' encoding='UTF-8'?>
<map><node id='1' lat='49.0' lon='8.4' /></map>
