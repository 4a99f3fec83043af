<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: checker3d across integer boundaries and negative coordinates; the centre row is y = -3, the centre column z = -2 (33 x 33) -->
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
            <lookat origin="0, -3, -2" target="-10, -3, -2" up="0, 1, 0"/>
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
        <point name="position" x="-2" y="1" z="-1"/>
        <rgb name="intensity" value="1"/>
    </emitter>

    <!-- The brief's pattern, int() truncating toward zero: the cells touching 0 are twice as wide -->
    <bsdf type="phong" id="trunc">
        <texture type="checker3d" name="diffuse_reflectance">
            <string name="axes" value="yz"/>
            <string name="rounding" value="trunc"/>
            <rgb name="color0" value="0.1, 0.1, 0.1"/>
            <rgb name="color1" value="0.8, 0, 0.8"/>
        </texture>
        <rgb name="specular_reflectance" value="0"/>
    </bsdf>

    <!-- The seamless pattern, floor() -->
    <bsdf type="phong" id="floor">
        <texture type="checker3d" name="diffuse_reflectance">
            <string name="axes" value="xz"/>
            <string name="rounding" value="floor"/>
            <rgb name="color0" value="0.9, 0.9, 0.9"/>
            <rgb name="color1" value="0.1, 0.4, 0.1"/>
        </texture>
        <rgb name="specular_reflectance" value="0"/>
    </bsdf>

    <!-- the wall, x = -10, facing +x, trunc -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="20"/> <rotate y="1" angle="90"/> <translate x="-10"/>
        </transform>
        <ref id="trunc"/>
    </shape>

    <!-- the floor, y = -6.3 (3.3 below the camera): the centre column runs along its cell line z = -2 too; no other pixel-centre ray meets an integer line exactly -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="20"/> <rotate x="1" angle="-90"/> <translate y="-6.3"/>
        </transform>
        <ref id="floor"/>
    </shape>
</scene>
