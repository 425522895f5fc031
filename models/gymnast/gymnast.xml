<mujoco model="gymnast">
  <!--
    Planar free-flying three-link gymnast (Nam & Kim): torso, one arm, one leg.
    Values are gymnast_mj.case.DIVE_PARAMS: M=40 J=1.052 m1=10 l1=0.6 J1=0.001
    m2=15 l2=0.9 J2=0.001 r=0.15 (SI units). See README.md for the conventions.
  -->
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>

  <option gravity="0 0 0" timestep="0.0005" integrator="RK4">
    <flag contact="disable"/>
  </option>

  <default>
    <default class="gymnast">
      <joint type="hinge" axis="0 0 -1" damping="0" armature="0" frictionloss="0"/>
      <default class="visual">
        <geom type="capsule" contype="0" conaffinity="0" group="2" mass="0" material="skin"/>
        <default class="suit">
          <geom material="suit"/>
        </default>
        <default class="hair">
          <geom type="sphere" material="hair"/>
        </default>
      </default>
      <default class="position_servo">
        <position kp="2000"/>
      </default>
      <default class="velocity_servo">
        <velocity kv="100"/>
      </default>
      <default class="feedforward">
        <motor gear="1"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="skin" rgba="0.87 0.66 0.53 1" specular="0.2" shininess="0.3"/>
    <material name="suit" rgba="0.72 0.09 0.16 1" specular="0.4" shininess="0.6"/>
    <material name="hair" rgba="0.22 0.13 0.07 1" specular="0.1" shininess="0.2"/>
  </asset>

  <worldbody>
    <!-- Body x: torso axis (head at +x); body z: plane normal (world +y at qpos0). -->
    <body name="torso" childclass="gymnast" pos="0 0 0" quat="0.70710678 -0.70710678 0 0">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="40" diaginertia="1.052 1.052 1.052"/>
      <geom name="trunk" class="suit" fromto="-0.15 0 0 0.15 0 0" size="0.13"/>
      <geom name="shoulders" class="suit" fromto="0.12 0 -0.16 0.12 0 0.16" size="0.085"/>
      <geom name="pelvis" class="suit" fromto="-0.15 0 -0.09 -0.15 0 0.09" size="0.115"/>
      <geom name="neck" class="visual" fromto="0.15 0 0 0.3 0 0" size="0.055"/>
      <geom name="head" class="visual" type="sphere" pos="0.4 0 0" size="0.12"/>
      <geom name="hair" class="hair" pos="0.42 0.03 0" size="0.115"/>
      <geom name="nose" class="visual" type="sphere" pos="0.39 -0.12 0" size="0.025"/>

      <!-- Shoulder at +r; arm CG at l1 along the arm; fingertips at 2 l1. -->
      <body name="arm" pos="0.15 0 0">
        <joint name="shoulder" axis="0 0 -1"/>
        <inertial pos="0.6 0 0" mass="10" diaginertia="0.001 0.001 0.001"/>
        <geom name="upper_arm_left" class="visual" fromto="0 0 0.21 0.6 0 0.21" size="0.055"/>
        <geom name="upper_arm_right" class="visual" fromto="0 0 -0.21 0.6 0 -0.21" size="0.055"/>
        <geom name="forearm_left" class="visual" fromto="0.6 0 0.21 1.2 0 0.21" size="0.045"/>
        <geom name="forearm_right" class="visual" fromto="0.6 0 -0.21 1.2 0 -0.21" size="0.045"/>
        <geom name="hand_left" class="visual" type="sphere" pos="1.2 0 0.21" size="0.055"/>
        <geom name="hand_right" class="visual" type="sphere" pos="1.2 0 -0.21" size="0.055"/>
      </body>

      <!-- Hip at -r; leg CG at l2 along the leg; feet at 2 l2. -->
      <body name="leg" pos="-0.15 0 0">
        <joint name="hip" axis="0 0 -1"/>
        <inertial pos="-0.9 0 0" mass="15" diaginertia="0.001 0.001 0.001"/>
        <geom name="thigh_left" class="visual" fromto="0 0 0.095 -0.9 0 0.095" size="0.095"/>
        <geom name="thigh_right" class="visual" fromto="0 0 -0.095 -0.9 0 -0.095" size="0.095"/>
        <geom name="shin_left" class="visual" fromto="-0.9 0 0.095 -1.8 0 0.095" size="0.065"/>
        <geom name="shin_right" class="visual" fromto="-0.9 0 -0.095 -1.8 0 -0.095" size="0.065"/>
        <geom name="foot_left" class="visual" type="sphere" pos="-1.8 0 0.095" size="0.065"/>
        <geom name="foot_right" class="visual" type="sphere" pos="-1.8 0 -0.095" size="0.065"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="shoulder_position" class="position_servo" joint="shoulder"/>
    <position name="hip_position" class="position_servo" joint="hip"/>
    <velocity name="shoulder_velocity" class="velocity_servo" joint="shoulder"/>
    <velocity name="hip_velocity" class="velocity_servo" joint="hip"/>
    <motor name="shoulder_torque" class="feedforward" joint="shoulder"/>
    <motor name="hip_torque" class="feedforward" joint="hip"/>
  </actuator>

  <sensor>
    <subtreeangmom name="angmom" body="torso"/>
    <subtreelinvel name="com_linvel" body="torso"/>
    <subtreecom name="com" body="torso"/>
    <jointactuatorfrc name="shoulder_actuator_torque" joint="shoulder"/>
    <jointactuatorfrc name="hip_actuator_torque" joint="hip"/>
  </sensor>
</mujoco>
