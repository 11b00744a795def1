<!-- An ANYmal-C-like quadruped, written for dppo from public facts (docs/FACTS.md section 4):
     12 joints (HAA, HFE, KFE per leg, in the order LF, RF, LH, RH), about 47 kg, hips at
     (+-0.30, +-0.10, 0) m, thigh 0.285 m, shank to foot 0.33 m, foot spheres of 0.03 m.
     Torques come from the task's actuator model (PD by default) through direct motors.
     Collision: only robot-terrain pairs (robot geoms contype 0 / conaffinity 1, terrain the
     reverse); feet are contacts, thigh/shank capsules are penalised, the base boxes end an
     episode. Terrain friction decides contact friction (MuJoCo takes the larger of the pair).
     Opens in MuJoCo's `simulate` as is (a flat floor); dppo replaces the floor line by the
     task's terrain. -->
<mujoco model="anymal_c_like">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.005" iterations="20" tolerance="1e-8" solver="Newton" cone="elliptic" impratio="100"/>
  <!-- small per-env memory: contacts and constraints of one robot on terrain, a small stack;
       one geom user number: the terrain's mark for dppo's collider (terrain_collider.h) -->
  <size njmax="150" nconmax="40" nstack="20000" nuser_geom="1"/>
  <default>
    <joint armature="0.01" damping="0" limited="true"/>
    <geom contype="0" conaffinity="1" condim="3" friction="0.01 0.005 0.0001" rgba="0.85 0.45 0.1 1"/>
    <motor ctrllimited="true" ctrlrange="-80 80"/>
    <default class="foot"><geom rgba="0.1 0.1 0.1 1"/></default>
    <default class="penalized"><geom rgba="0.3 0.3 0.3 1"/></default>
    <default class="base"><geom rgba="0.85 0.45 0.1 1"/></default>
  </default>
  <asset>
    <!-- terrain assets -->
    <texture name="grid" type="2d" builtin="checker" rgb1="0.25 0.3 0.35" rgb2="0.35 0.4 0.45" width="512" height="512"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.85" rgb2="0.1 0.12 0.15" width="16" height="128"/>
    <material name="grid" texture="grid" texrepeat="8 8" texuniform="true"/>
  </asset>
  <worldbody>
    <light directional="true" pos="0 0 5" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="0 0 0.05" contype="1" conaffinity="0" friction="1 0.005 0.0001" material="grid" rgba="1 1 1 1"/>
    <body name="base" pos="0 0 0.6">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="27" diaginertia="0.23 0.9 0.95"/>
      <geom name="base" class="base" type="box" size="0.29 0.07 0.09"/>
      <geom name="base_front" class="base" type="box" pos="0.33 0 0.02" size="0.04 0.1 0.06"/>
      <geom name="base_rear" class="base" type="box" pos="-0.33 0 0.02" size="0.04 0.1 0.06"/>
      <body name="LF_HIP" pos="0.30 0.10 0">
        <joint name="LF_HAA" axis="1 0 0" range="-0.72 0.49"/>
        <inertial pos="0.04 0.03 0" mass="2.0" diaginertia="0.003 0.003 0.003"/>
        <body name="LF_THIGH" pos="0.06 0.08 0">
          <joint name="LF_HFE" axis="0 1 0" range="-2.5 2.5"/>
          <inertial pos="0 0.02 -0.14" mass="2.5" diaginertia="0.02 0.02 0.004"/>
          <geom name="LF_THIGH" class="penalized" type="capsule" fromto="0 0.02 -0.04 0 0.02 -0.25" size="0.04"/>
          <body name="LF_SHANK" pos="0 0.02 -0.285">
            <joint name="LF_KFE" axis="0 1 0" range="-2.7 0.1"/>
            <inertial pos="0 0 -0.15" mass="0.6" diaginertia="0.006 0.006 0.0005"/>
            <geom name="LF_SHANK" class="penalized" type="capsule" fromto="0 0 -0.04 0 0 -0.27" size="0.025"/>
            <geom name="LF_FOOT" class="foot" type="sphere" pos="0 0 -0.33" size="0.03"/>
          </body>
        </body>
      </body>
      <body name="RF_HIP" pos="0.30 -0.10 0">
        <joint name="RF_HAA" axis="1 0 0" range="-0.49 0.72"/>
        <inertial pos="0.04 -0.03 0" mass="2.0" diaginertia="0.003 0.003 0.003"/>
        <body name="RF_THIGH" pos="0.06 -0.08 0">
          <joint name="RF_HFE" axis="0 1 0" range="-2.5 2.5"/>
          <inertial pos="0 -0.02 -0.14" mass="2.5" diaginertia="0.02 0.02 0.004"/>
          <geom name="RF_THIGH" class="penalized" type="capsule" fromto="0 -0.02 -0.04 0 -0.02 -0.25" size="0.04"/>
          <body name="RF_SHANK" pos="0 -0.02 -0.285">
            <joint name="RF_KFE" axis="0 1 0" range="-2.7 0.1"/>
            <inertial pos="0 0 -0.15" mass="0.6" diaginertia="0.006 0.006 0.0005"/>
            <geom name="RF_SHANK" class="penalized" type="capsule" fromto="0 0 -0.04 0 0 -0.27" size="0.025"/>
            <geom name="RF_FOOT" class="foot" type="sphere" pos="0 0 -0.33" size="0.03"/>
          </body>
        </body>
      </body>
      <body name="LH_HIP" pos="-0.30 0.10 0">
        <joint name="LH_HAA" axis="1 0 0" range="-0.72 0.49"/>
        <inertial pos="-0.04 0.03 0" mass="2.0" diaginertia="0.003 0.003 0.003"/>
        <body name="LH_THIGH" pos="-0.06 0.08 0">
          <joint name="LH_HFE" axis="0 1 0" range="-2.5 2.5"/>
          <inertial pos="0 0.02 -0.14" mass="2.5" diaginertia="0.02 0.02 0.004"/>
          <geom name="LH_THIGH" class="penalized" type="capsule" fromto="0 0.02 -0.04 0 0.02 -0.25" size="0.04"/>
          <body name="LH_SHANK" pos="0 0.02 -0.285">
            <joint name="LH_KFE" axis="0 1 0" range="-0.1 2.7"/>
            <inertial pos="0 0 -0.15" mass="0.6" diaginertia="0.006 0.006 0.0005"/>
            <geom name="LH_SHANK" class="penalized" type="capsule" fromto="0 0 -0.04 0 0 -0.27" size="0.025"/>
            <geom name="LH_FOOT" class="foot" type="sphere" pos="0 0 -0.33" size="0.03"/>
          </body>
        </body>
      </body>
      <body name="RH_HIP" pos="-0.30 -0.10 0">
        <joint name="RH_HAA" axis="1 0 0" range="-0.49 0.72"/>
        <inertial pos="-0.04 -0.03 0" mass="2.0" diaginertia="0.003 0.003 0.003"/>
        <body name="RH_THIGH" pos="-0.06 -0.08 0">
          <joint name="RH_HFE" axis="0 1 0" range="-2.5 2.5"/>
          <inertial pos="0 -0.02 -0.14" mass="2.5" diaginertia="0.02 0.02 0.004"/>
          <geom name="RH_THIGH" class="penalized" type="capsule" fromto="0 -0.02 -0.04 0 -0.02 -0.25" size="0.04"/>
          <body name="RH_SHANK" pos="0 -0.02 -0.285">
            <joint name="RH_KFE" axis="0 1 0" range="-0.1 2.7"/>
            <inertial pos="0 0 -0.15" mass="0.6" diaginertia="0.006 0.006 0.0005"/>
            <geom name="RH_SHANK" class="penalized" type="capsule" fromto="0 0 -0.04 0 0 -0.27" size="0.025"/>
            <geom name="RH_FOOT" class="foot" type="sphere" pos="0 0 -0.33" size="0.03"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="LF_HAA" joint="LF_HAA"/>
    <motor name="LF_HFE" joint="LF_HFE"/>
    <motor name="LF_KFE" joint="LF_KFE"/>
    <motor name="RF_HAA" joint="RF_HAA"/>
    <motor name="RF_HFE" joint="RF_HFE"/>
    <motor name="RF_KFE" joint="RF_KFE"/>
    <motor name="LH_HAA" joint="LH_HAA"/>
    <motor name="LH_HFE" joint="LH_HFE"/>
    <motor name="LH_KFE" joint="LH_KFE"/>
    <motor name="RH_HAA" joint="RH_HAA"/>
    <motor name="RH_HFE" joint="RH_HFE"/>
    <motor name="RH_KFE" joint="RH_KFE"/>
  </actuator>
</mujoco>
