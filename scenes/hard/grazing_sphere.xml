<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: rays tangent to a sphere (silhouette and terminator) and shadow rays grazing it onto a wall -->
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
        <point name="position" x="2" y="1" z="0"/>
        <rgb name="intensity" value="1"/>
    </emitter>

    <!-- the wall, z = -20 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="40"/> <translate z="-20"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.5, 0.5, 0.5"/>
            <rgb name="specular_reflectance" value="0"/>
        </bsdf>
    </shape>

    <!-- radius 1.7378517000345544: tangent to the pixel-centre rays of the centre row, columns 8 and 24, at 33 x 33 -->
    <shape type="sphere">
        <point name="center" x="0" y="0" z="-10"/>
        <float name="radius" value="1.7378517000345544"/>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.9, 0.2, 0.1"/>
            <rgb name="specular_reflectance" value="1"/>
            <float name="exponent" value="30"/>
        </bsdf>
    </shape>
</scene>
