<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
    <COMAKTool>
    <!--Path to .osim model to use in COMAK simulation.-->
    <model_file>../../lenhart2015.osim</model_file>
    <!--Path to input .sto file containing joint angles vs time for all prescribed, primary, and secondary coordinates.-->
    <coordinates_file>overground_17_ik_dd483ab.mot</coordinates_file>
    <!--Path to .xml file that defines the ExternalLoads applied to the model.-->
    <external_loads_file>../../walking/overground_17_ext_loads.xml</external_loads_file>
    <!--Path to folder where all results files will be written.-->
    <results_directory>../results/comak_muscle_weights/</results_directory>
    <!--Prefix to all results files names.-->
    <results_prefix>walking_muscle_weights</results_prefix>
    <!--Replace the model ForceSet with the forces listed in force_set_file. If false, force_set_file forces are appended to the existing model force set. The default value is false.-->
    <replace_force_set>false</replace_force_set>
    <!--Path to .xml file containing an additional ForceSet.-->
    <force_set_file>../../../models/lenhart2015/lenhart2015_reserve_actuators.xml</force_set_file>
    <!--First time step of COMAK simulation.-->
    <start_time>1.21</start_time>
    <!--Last time step of COMAK simulation.-->
    <stop_time>2.32</stop_time>
    <!--Time increment between steps in COMAK simulation. Set to -1 to use the time step in the input coordinates_file. The default value is -1.-->
    <time_step>0.01</time_step>
    <!--Lowpass filter frequency for input kinematics. If set to -1, no filtering is applied. The default value is -1.-->
    <lowpass_filter_frequency>6</lowpass_filter_frequency>
    <!--Print the processed input Coordinate values, speeds, and accelerations to a .sto file. These kinematics are used directly within the COMAK optimization and can be helpful for debugging.-->
    <print_processed_input_kinematics>false</print_processed_input_kinematics>
    <!--List the paths to the Prescribed Coordinates in the model.-->
    <prescribed_coordinates>/jointset/gnd_pelvis/pelvis_tx /jointset/gnd_pelvis/pelvis_ty /jointset/gnd_pelvis/pelvis_tz /jointset/gnd_pelvis/pelvis_tilt /jointset/gnd_pelvis/pelvis_list /jointset/gnd_pelvis/pelvis_rot /jointset/subtalar_r/subt_angle_r /jointset/mtp_r/mtp_angle_r /jointset/hip_l/hip_flex_l /jointset/hip_l/hip_add_l /jointset/hip_l/hip_rot_l /jointset/pf_l/pf_l_r3 /jointset/pf_l/pf_l_tx /jointset/pf_l/pf_l_ty /jointset/knee_l/knee_flex_l /jointset/ankle_l/ankle_flex_l /jointset/subtalar_l/subt_angle_l /jointset/mtp_l/mtp_angle_l /jointset/pelvis_torso/lumbar_ext /jointset/pelvis_torso/lumbar_latbend /jointset/pelvis_torso/lumbar_rot /jointset/torso_neckhead/neck_ext /jointset/torso_neckhead/neck_latbend /jointset/torso_neckhead/neck_rot /jointset/acromial_r/arm_add_r /jointset/acromial_r/arm_flex_r /jointset/acromial_r/arm_rot_r /jointset/elbow_r/elbow_flex_r /jointset/radioulnar_r/pro_sup_r /jointset/radius_hand_r/wrist_flex_r /jointset/acromial_l/arm_add_l /jointset/acromial_l/arm_flex_l /jointset/acromial_l/arm_rot_l /jointset/elbow_l/elbow_flex_l /jointset/radioulnar_l/pro_sup_l /jointset/radius_hand_l/wrist_flex_l</prescribed_coordinates>
    <!--List the paths to the Primary Coordinates in the model.-->
    <primary_coordinates>/jointset/hip_r/hip_flex_r /jointset/hip_r/hip_add_r /jointset/hip_r/hip_rot_r /jointset/knee_r/knee_flex_r /jointset/ankle_r/ankle_flex_r</primary_coordinates>
    <!--List of COMAKSecondaryCoodinate objects.-->
    <COMAKSecondaryCoordinateSet>
        <objects>
            <COMAKSecondaryCoordinate name = "knee_add_r">
                <!--Path to coordinate in model.-->
                <coordinate>/jointset/knee_r/knee_add_r </coordinate>
                <!--Coefficient to penalize frame-to-frame changes in predicted secondary coordinate values. The default value is 1.0.-->
                <comak_damping>5</comak_damping>
                <!--Limit on the maximum frame-to-frame changes in secondary coordinate values. The default value is 0.05.-->
                <max_change>0.05</max_change>
            </COMAKSecondaryCoordinate>
            <COMAKSecondaryCoordinate name = "knee_rot_r">
                <!--Path to coordinate in model.-->
                <coordinate>/jointset/knee_r/knee_rot_r </coordinate>
                <!--Coefficient to penalize frame-to-frame changes in predicted secondary coordinate values. The default value is 1.0.-->
                <comak_damping>5</comak_damping>
                <!--Limit on the maximum frame-to-frame changes in secondary coordinate values. The default value is 0.05.-->
                <max_change>0.05</max_change>
            </COMAKSecondaryCoordinate>
            <COMAKSecondaryCoordinate name = "knee_tx_r">
                <!--Path to coordinate in model.-->
                <coordinate>/jointset/knee_r/knee_tx_r </coordinate>
                <!--Coefficient to penalize frame-to-frame changes in predicted secondary coordinate values. The default value is 1.0.-->
                <comak_damping>200</comak_damping>
                <!--Limit on the maximum frame-to-frame changes in secondary coordinate values. The default value is 0.05.-->
                <max_change>0.05</max_change>
            </COMAKSecondaryCoordinate>
            <COMAKSecondaryCoordinate name = "knee_ty_r">
                <!--Path to coordinate in model.-->
                <coordinate>/jointset/knee_r/knee_ty_r </coordinate>
                <!--Coefficient to penalize frame-to-frame changes in predicted secondary coordinate values. The default value is 1.0.-->
                <comak_damping>200</comak_damping>
                <!--Limit on the maximum frame-to-frame changes in secondary coordinate values. The default value is 0.05.-->
                <max_change>0.05</max_change>
            </COMAKSecondaryCoordinate>
            <COMAKSecondaryCoordinate name = "knee_tz_r">
                <!--Path to coordinate in model.-->
                <coordinate>/jointset/knee_r/knee_tz_r </coordinate>
                <!--Coefficient to penalize frame-to-frame changes in predicted secondary coordinate values. The default value is 1.0.-->
                <comak_damping>200</comak_damping>
                <!--Limit on the maximum frame-to-frame changes in secondary coordinate values. The default value is 0.05.-->
                <max_change>0.05</max_change>
            </COMAKSecondaryCoordinate>
            <COMAKSecondaryCoordinate name = "pf_flex_r">
                <!--Path to coordinate in model.-->
                <coordinate>/jointset/pf_r/pf_flex_r </coordinate>
                <!--Coefficient to penalize frame-to-frame changes in predicted secondary coordinate values. The default value is 1.0.-->
                <comak_damping>0.1</comak_damping>
                <!--Limit on the maximum frame-to-frame changes in secondary coordinate values. The default value is 0.05.-->
                <max_change>0.05</max_change>
            </COMAKSecondaryCoordinate>
            <COMAKSecondaryCoordinate name = "pf_rot_r">
                <!--Path to coordinate in model.-->
                <coordinate>/jointset/pf_r/pf_rot_r </coordinate>
                <!--Coefficient to penalize frame-to-frame changes in predicted secondary coordinate values. The default value is 1.0.-->
                <comak_damping>2</comak_damping>
                <!--Limit on the maximum frame-to-frame changes in secondary coordinate values. The default value is 0.05.-->
                <max_change>0.05</max_change>
            </COMAKSecondaryCoordinate>
            <COMAKSecondaryCoordinate name = "pf_tilt_r">
                <!--Path to coordinate in model.-->
                <coordinate>/jointset/pf_r/pf_tilt_r </coordinate>
                <!--Coefficient to penalize frame-to-frame changes in predicted secondary coordinate values. The default value is 1.0.-->
                <comak_damping>2</comak_damping>
                <!--Limit on the maximum frame-to-frame changes in secondary coordinate values. The default value is 0.05.-->
                <max_change>0.05</max_change>
            </COMAKSecondaryCoordinate>
            <COMAKSecondaryCoordinate name = "pf_tx_r">
                <!--Path to coordinate in model.-->
                <coordinate>/jointset/pf_r/pf_tx_r </coordinate>
                <!--Coefficient to penalize frame-to-frame changes in predicted secondary coordinate values. The default value is 1.0.-->
                <comak_damping>30</comak_damping>
                <!--Limit on the maximum frame-to-frame changes in secondary coordinate values. The default value is 0.05.-->
                <max_change>0.05</max_change>
            </COMAKSecondaryCoordinate>
            <COMAKSecondaryCoordinate name = "pf_ty_r">
                <!--Path to coordinate in model.-->
                <coordinate>/jointset/pf_r/pf_ty_r </coordinate>
                <!--Coefficient to penalize frame-to-frame changes in predicted secondary coordinate values. The default value is 1.0.-->
                <comak_damping>30</comak_damping>
                <!--Limit on the maximum frame-to-frame changes in secondary coordinate values. The default value is 0.05.-->
                <max_change>0.05</max_change>
            </COMAKSecondaryCoordinate>
            <COMAKSecondaryCoordinate name = "pf_tz_r">
                <!--Path to coordinate in model.-->
                <coordinate>/jointset/pf_r/pf_tz_r </coordinate>
                <!--Coefficient to penalize frame-to-frame changes in predicted secondary coordinate values. The default value is 1.0.-->
                <comak_damping>30</comak_damping>
                <!--Limit on the maximum frame-to-frame changes in secondary coordinate values. The default value is 0.05.-->
                <max_change>0.05</max_change>
            </COMAKSecondaryCoordinate>
        </objects>
        <groups />
    </COMAKSecondaryCoordinateSet>
    <!--Perform a forward simulation to settle secondary coordinates into equilbrium at initial time step of COMAK. The default value is true.-->
    <settle_secondary_coordinates_at_start>true</settle_secondary_coordinates_at_start>
    <!--Set the maximum change in secondary coordinates between timesteps that defines equilibrium. Once the change in all COMAKSecondaryCoordinate values is smaller than the settle_threshold, the settling simulation is stopped. The default value is 1e-5.-->
    <settle_threshold>1e-4</settle_threshold>
    <!--Set the integrator accuracy for initializing forward simulation. The default value is 1e-6.-->
    <settle_accuracy>1e-5</settle_accuracy>
    <!--Limit on the number of internal steps that can be taken by BDF integrator initializing forward simulation. If -1, then there is no limit. The Default value is -1.-->
    <settle_internal_step_limit>50000</settle_internal_step_limit>
    <!--Print the model states during the forward simulation to a .sto file in the settle_sim_results_dir.-->
    <print_settle_sim_results>true</print_settle_sim_results>
    <!--Path to the directory where the settling forward simulation results will be printed.-->
    <settle_sim_results_directory>../results/comak_muscle_weights</settle_sim_results_directory>
    <!--Prefix to settle simulation results file names.-->
    <settle_sim_results_prefix>walking_settle_sim_muscle_weights</settle_sim_results_prefix>
    <!--Maximum number of COMAK iterations per time step allowed for the the simulated model accelerations to converge to the input observed acceleration values. The default value is 25.-->
    <max_iterations>25</max_iterations>
    <!--Acceptable difference between the simulated accelerations (udots) and input observed accelerations to determine if the COMAK solution at each time step has converged. The default value is 1.0.-->
    <udot_tolerance>1</udot_tolerance>
    <!--Maximum acceptable difference between simulated and observed accelerations (udots) that is still used if no COMAK iterations converge. If the max difference between the udots for all iterations is greater than udot_worse_case_tolerance then no acceptable COMAK solution was found, and the solution from previous time step is used for the current time step. The default value is 50.0.-->
    <udot_worse_case_tolerance>50</udot_worse_case_tolerance>
    <!--The size of the perturbation applied to COMAKSecondaryCoordinates when computing the gradient of the acceleration constraints in the COMAK optimization to changes in the secondary coordinate values. The default value is 1e-8.-->
    <unit_udot_epsilon>1e-8</unit_udot_epsilon>
    <!--The weighting on Smith2018ArticularContactForce potential energy term in COMAK cost function. The default value is 0.-->
    <contact_energy_weight>0</contact_energy_weight>
    <!--List of COMAKCostFunctionWeight objects.-->
    <COMAKCostFunctionParameterSet>
        <objects>
            <COMAKCostFunctionParameter name = "gasmed_r">
                <!--Path to actuator in model.-->
                <actuator>/forceset/gasmed_r</actuator>
                <Constant name="weight">
                    <value>4</value>
                </Constant>
            </COMAKCostFunctionParameter>
            <COMAKCostFunctionParameter name = "gaslat_r">
                <!--Path to actuator in model.-->
                <actuator>/forceset/gaslat_r</actuator>
                <Constant name="weight">
                    <value>7</value>
                </Constant>
            </COMAKCostFunctionParameter>
            <COMAKCostFunctionParameter name = "soleus_r">
                <!--Path to actuator in model.-->
                <actuator>/forceset/soleus_r</actuator>
                <Constant name="weight">
                    <value>0.9</value>
                </Constant>
            </COMAKCostFunctionParameter>
            <COMAKCostFunctionParameter name = "recfem_r">
                <!--Path to actuator in model.-->
                <actuator>/forceset/recfem_r</actuator>
                <Constant name="weight">
                    <value>3</value>
                </Constant>
            </COMAKCostFunctionParameter>
            <COMAKCostFunctionParameter name = "glmed1_r">
                <!--Path to actuator in model.-->
                <actuator>/forceset/glmed1_r</actuator>
                <Constant name="weight">
                    <value>0.9</value>
                </Constant>
            </COMAKCostFunctionParameter>
            <COMAKCostFunctionParameter name = "glmed2_r">
                <!--Path to actuator in model.-->
                <actuator>/forceset/glmed2_r</actuator>
                <Constant name="weight">
                    <value>0.9</value>
                </Constant>
            </COMAKCostFunctionParameter>
            <COMAKCostFunctionParameter name = "glmed3_r">
                <!--Path to actuator in model.-->
                <actuator>/forceset/glmed3_r</actuator>
                <Constant name="weight">
                    <value>0.9</value>
                </Constant>
            </COMAKCostFunctionParameter>
            <COMAKCostFunctionParameter name = "glmin1_r">
                <!--Path to actuator in model.-->
                <actuator>/forceset/glmin1_r</actuator>
                <Constant name="weight">
                    <value>0.9</value>
                </Constant>
            </COMAKCostFunctionParameter>
            <COMAKCostFunctionParameter name = "glmin2_r">
                <!--Path to actuator in model.-->
                <actuator>/forceset/glmin2_r</actuator>
                <Constant name="weight">
                    <value>0.9</value>
                </Constant>
            </COMAKCostFunctionParameter>
            <COMAKCostFunctionParameter name = "glmin3_r">
                <!--Path to actuator in model.-->
                <actuator>/forceset/glmin3_r</actuator>
                <Constant name="weight">
                    <value>0.9</value>
                </Constant>
            </COMAKCostFunctionParameter>
            <COMAKCostFunctionParameter name = "bflh_r">
                <!--Path to actuator in model.-->
                <actuator>/forceset/"bflh_r</actuator>
                <Constant name="weight">
                    <value>2</value>
                </Constant>
            </COMAKCostFunctionParameter>
            <COMAKCostFunctionParameter name = "bfsh_r">
                <!--Path to actuator in model.-->
                <actuator>/forceset/bfsh_r</actuator>
                <Constant name="weight">
                    <value>2</value>
                </Constant>
            </COMAKCostFunctionParameter>
            <COMAKCostFunctionParameter name = "semiten_r">
                <!--Path to actuator in model.-->
                <actuator>/forceset/semiten_r</actuator>
                <Constant name="weight">
                    <value>2</value>
                </Constant>
            </COMAKCostFunctionParameter>
            <COMAKCostFunctionParameter name = "semimem_r">
                <!--Path to actuator in model.-->
                <actuator>/forceset/semimem_r</actuator>
                <Constant name="weight">
                    <value>2</value>
                </Constant>
            </COMAKCostFunctionParameter>
        </objects>
        <groups />
    </COMAKCostFunctionParameterSet>
    <!--Use SimTK visualizer to display simulations in progress. The default value is false.-->
    <use_visualizer>false</use_visualizer>
    <!--Level of debug information reported (0: low, 1: medium, 2: high)-->
    <verbose>0</verbose>
    <!--Analyses to be performedthroughout the COMAK simulation.-->
    <AnalysisSet>
        <objects>
        </objects>
        <groups />
    </AnalysisSet>
    </COMAKTool>
</OpenSimDocument>
