<Grid>
	<Position X="5" Y="7" Dir="0"/>
	<Position X="1" Y="1" Dir="0"/>
	<Position X="27" Y="13" Dir="180"/>
	<Position X="1" Y="13" Dir="0"/>
	<Position X="27" Y="1" Dir="180"/>
</Grid>
