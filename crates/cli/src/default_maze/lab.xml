<Lab Name="ciberpath default maze" Height="14" Width="28">
	<Beacon X="9" Y="1" Height="4"/>
	<Target X="9" Y="1" Radius="1"/>
	<Row Pos="12" Pattern="                 |     |                 "/>
	<Row Pos="11" Pattern="  +--+  +--+  +  +--+  +  +--+--+  +--+  "/>
	<Row Pos="10" Pattern="  |                 |     |     |  |     "/>
	<Row Pos="9" Pattern="  +--+--+--+  +--+  +--+--+  +  +  +  +--"/>
	<Row Pos="8" Pattern="           |     |           |     |  |  "/>
	<Row Pos="7" Pattern="--+--+  +--+--+  +  +  +--+  +--+  +  +  "/>
	<Row Pos="6" Pattern="        |        |  |     |  |     |     "/>
	<Row Pos="5" Pattern="  +--+  +  +  +  +--+  +  +--+  +  +--+  "/>
	<Row Pos="4" Pattern="     |  |  |  |        |        |     |  "/>
	<Row Pos="3" Pattern="  +  +--+  +  +--+--+--+--+--+  +--+  +  "/>
	<Row Pos="2" Pattern="  |     |  |                    |     |  "/>
	<Row Pos="1" Pattern="  +--+  +  +  +--+  +  +--+--+--+  +--+  "/>
	<Row Pos="0" Pattern="     |              |              |     "/>
</Lab>
