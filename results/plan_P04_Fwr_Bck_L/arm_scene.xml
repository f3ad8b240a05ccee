<mujoco model="anmrehab_arm_scene">
  <compiler angle="radian"/>

  <option gravity="0 0 0" integrator="implicitfast"/>

  <size nkey="1"/>

  <default>
    <geom type="capsule" contype="0" conaffinity="0" rgba="0.85 0.65 0.5 1"/>
  </default>

  <worldbody>
    <geom name="torso" size="0.09 0.235" pos="-0.08 0 -0.215" rgba="0.5 0.5 0.6 0.4"/>
    <geom name="floor" size="1.5 1.5 0.05" pos="0 0 -0.9" type="plane" rgba="0.85 0.87 0.9 1"/>
    <light name="light" pos="0.6 -0.6 1.5" dir="-0.348155 0.348155 -0.870388"/>
    <body name="girdle">
      <joint name="shrug" range="-0.0872665 0.610865" axis="-1 0 0" limited="true"/>
      <geom name="girdle" size="0.03 0.09" pos="0 -0.09 0" quat="0.707107 -0.707107 0 0"/>
      <body name="upper_arm" pos="0 -0.18 0">
        <joint name="swing" range="-0.436332 1.48353" limited="true"/>
        <joint name="side_lift" range="-0.0872665 1.48353" axis="-1 0 0" limited="true"/>
        <joint name="up_lift" range="-0.436332 1.48353" axis="0 -1 0" limited="true"/>
        <geom name="upper_arm" size="0.045 0.15" pos="0 0 -0.15"/>
        <body name="forearm" pos="0 0 -0.3">
          <joint name="elbow" range="0.0872665 2.35619" axis="0 -1 0" limited="true"/>
          <geom name="forearm" size="0.035 0.13" pos="0 0 -0.13"/>
          <body name="hand" pos="0 0 -0.26">
            <joint name="wrist" range="-1.22173 1.39626" axis="1 0 0" limited="true"/>
            <geom name="hand" size="0.03 0.05" pos="0 0 -0.05"/>
            <body name="fingers" pos="0 0 -0.1">
              <joint name="fingers" range="0 1.5708" axis="1 0 0" limited="true"/>
              <geom name="fingers" size="0.012 0.04" pos="0 0 -0.04"/>
              <site name="fingertip" size="0.01" pos="0 0 -0.08"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general name="shrug" joint="shrug" ctrlrange="-0.0872665 0.610865" ctrllimited="true" input="pos" biastype="affine" gainprm="969.057" biasprm="0 -969.057 -61.6921"/>
    <general name="swing" joint="swing" ctrlrange="-0.436332 1.48353" ctrllimited="true" input="pos" biastype="affine" gainprm="467.633" biasprm="0 -467.633 -29.7704"/>
    <general name="side_lift" joint="side_lift" ctrlrange="-0.0872665 1.48353" ctrllimited="true" input="pos" biastype="affine" gainprm="462.247" biasprm="0 -462.247 -29.4276"/>
    <general name="up_lift" joint="up_lift" ctrlrange="-0.436332 1.48353" ctrllimited="true" input="pos" biastype="affine" gainprm="467.698" biasprm="0 -467.698 -29.7746"/>
    <general name="elbow" joint="elbow" ctrlrange="0.0872665 2.35619" ctrllimited="true" input="pos" biastype="affine" gainprm="74.4153" biasprm="0 -74.4153 -4.73743"/>
    <general name="wrist" joint="wrist" ctrlrange="-1.22173 1.39626" ctrllimited="true" input="pos" biastype="affine" gainprm="2.59171" biasprm="0 -2.59171 -0.164994"/>
    <general name="fingers" joint="fingers" ctrlrange="0 1.5708" ctrllimited="true" input="pos" biastype="affine" gainprm="0.10333" biasprm="0 -0.10333 -0.00657822"/>
  </actuator>

  <keyframe>
    <key name="rest" qpos="0 0 0 0 0.349066 0 0" ctrl="0 0 0 0 0.349066 0 0"/>
  </keyframe>
</mujoco>
