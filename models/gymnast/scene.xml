<mujoco model="gymnast scene">
  <include file="gymnast.xml"/>

  <!-- The viewer's free camera looks at center from 1.5 extent away, like the side camera. -->
  <statistic center="-0.12692308 0 0" extent="4"/>

  <visual>
    <headlight diffuse="0.35 0.35 0.35" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <rgba haze="0.15 0.25 0.35 1"/>
    <global azimuth="90" elevation="0" offwidth="1920" offheight="1080"/>
    <quality shadowsize="4096" offsamples="8"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.45 0.6 0.8" rgb2="0.08 0.12 0.2" width="512"
      height="3072"/>
    <texture type="2d" name="backdrop" builtin="checker" mark="edge" rgb1="0.25 0.33 0.44"
      rgb2="0.23 0.31 0.42" markrgb="0.36 0.44 0.55" width="300" height="300"/>
    <material name="backdrop" texture="backdrop" texuniform="true" texrepeat="1 1" reflectance="0"
      specular="0" shininess="0"/>
  </asset>

  <worldbody>
    <!-- Backdrop 6 m behind the plane of motion (world +y), facing the camera; visual only. -->
    <geom name="backdrop" type="plane" size="0 0 0.05" pos="0 6 0" xyaxes="1 0 0 0 0 1"
      material="backdrop" contype="0" conaffinity="0"/>
    <!-- Key light from the upper left, fill from the lower right; both follow the COM. -->
    <light name="key" mode="trackcom" pos="-3 -5 4" dir="0.45 0.7 -0.55" type="directional"
      diffuse="0.6 0.6 0.6" specular="0.3 0.3 0.3" castshadow="false"/>
    <light name="fill" mode="trackcom" pos="3 -5 -2" dir="-0.5 0.8 0.3" type="directional"
      diffuse="0.25 0.25 0.3" specular="0 0 0" castshadow="false"/>
    <!-- Side view, centred on the COM: looks along +y, world x to the right, world z up. -->
    <camera name="side" mode="trackcom" pos="-0.12692308 -6 0" xyaxes="1 0 0 0 0 1" fovy="45"/>
  </worldbody>
</mujoco>
