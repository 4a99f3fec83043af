<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: rectangles squashed to 1e-6 in one axis: slivers along the centre column and the centre row (odd sizes) -->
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
            <lookat origin="0, 0, 0" target="0, 0, -1" up="0, 1, 0"/>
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
        <point name="position" x="2" y="3" z="0"/>
        <rgb name="intensity" value="1"/>
    </emitter>

    <!-- the wall, z = -12 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="20"/> <translate z="-12"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.5, 0.5, 0.5"/>
            <rgb name="specular_reflectance" value="0"/>
        </bsdf>
    </shape>

    <!-- a vertical sliver, 2e-6 wide, x = 0 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1e-6" y="3" z="1"/> <translate z="-8"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.9, 0.1, 0.1"/>
            <rgb name="specular_reflectance" value="1"/>
            <float name="exponent" value="20"/>
        </bsdf>
    </shape>

    <!-- a horizontal mirror sliver, 2e-6 tall, y = 0 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="3" y="1e-6" z="1"/> <translate z="-9"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.1, 0.1, 0.9"/>
            <rgb name="specular_reflectance" value="1"/>
            <float name="exponent" value="20"/>
            <rgb name="reflectivity" value="0.5"/>
        </bsdf>
    </shape>
</scene>
