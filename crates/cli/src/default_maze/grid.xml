<Grid>
	<Position X="25" Y="5" Dir="0"/>
</Grid>
