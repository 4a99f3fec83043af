<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: the camera at the centre of a glass sphere: every camera ray leaves the glass head on -->
<scene version="3.0.0">
    <default name="width" value="33"/>
    <default name="height" value="33"/>
    <default name="spp" value="1"/>
    <default name="max_depth" value="6"/>

    <integrator type="whitted">
        <integer name="max_depth" value="$max_depth"/>
        <rgb name="ambient" value="0.2"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0.3, 0.4, 0" target="0.3, 0.4, -1" up="0, 1, 0"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
        <sampler type="stratified">
            <integer name="sample_count" value="$spp"/>
            <boolean name="jitter" value="false"/>
        </sampler>
    </sensor>

    <emitter type="point">
        <point name="position" x="0" y="9" z="0"/>
        <rgb name="intensity" value="1"/>
    </emitter>

    <bsdf type="phong" id="wall_pattern">
        <texture type="checker3d" name="diffuse_reflectance">
            <string name="axes" value="xy"/>
            <string name="rounding" value="floor"/>
            <rgb name="color0" value="0.9, 0.9, 0.2"/>
            <rgb name="color1" value="0.2, 0.3, 0.9"/>
        </texture>
        <rgb name="specular_reflectance" value="0"/>
    </bsdf>

    <!-- the wall ahead, z = -10, a checker -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="20"/> <translate z="-10"/>
        </transform>
        <ref id="wall_pattern"/>
    </shape>

    <!-- the wall behind the camera, z = 10 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="20"/> <rotate y="1" angle="180"/> <translate z="10"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.8, 0.3, 0.3"/>
            <rgb name="specular_reflectance" value="0"/>
        </bsdf>
    </shape>

    <!-- the floor, y = -3 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="20"/> <rotate x="1" angle="-90"/> <translate y="-3"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.4, 0.6, 0.4"/>
            <rgb name="specular_reflectance" value="0"/>
        </bsdf>
    </shape>

    <!-- the glass sphere around the camera -->
    <shape type="sphere" id="glass">
        <point name="center" x="0.3" y="0.4" z="0"/>
        <float name="radius" value="2"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1"/>
        </bsdf>
    </shape>
</scene>
