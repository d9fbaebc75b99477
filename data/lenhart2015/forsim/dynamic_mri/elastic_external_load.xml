<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
	<ExternalLoads name="elastic_external_load">
		<objects>
			<ExternalForce name="elastic_force">
				<applied_to_body>tibia_r</applied_to_body>
				<force_expressed_in_body>tibia_r</force_expressed_in_body>
				<point_expressed_in_body>tibia_r</point_expressed_in_body>
				<force_identifier>external_force_v</force_identifier>
				<point_identifier>external_force_p</point_identifier>
				<torque_identifier>external_torque_</torque_identifier>
			</ExternalForce>
		</objects>
		<groups />
		<datafile>elastic_load.sto</datafile>
	</ExternalLoads>
</OpenSimDocument>
