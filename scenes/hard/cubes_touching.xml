<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: two six-rectangle cubes sharing the face x = 0, their fronts and tops coplanar; the centre column (33 x 33) runs along the seam -->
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
            <lookat origin="0, 3, 8" target="0, 0, 0" up="0, 1, 0"/>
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
        <point name="position" x="1" y="6" z="5"/>
        <rgb name="intensity" value="1"/>
    </emitter>

    <bsdf type="phong" id="red">
        <rgb name="diffuse_reflectance" value="0.8, 0.2, 0.1"/>
        <rgb name="specular_reflectance" value="0"/>
    </bsdf>

    <bsdf type="phong" id="blue">
        <rgb name="diffuse_reflectance" value="0.1, 0.3, 0.8"/>
        <rgb name="specular_reflectance" value="0"/>
    </bsdf>

    <!-- cube A, [-2, 0] x [-1, 1] x [-1, 1]: six rectangles -->
    <!-- each face reaches 1e-5 past the cube's edges (scaled by 1.00001 in its own plane): Mitsuba's rectangles are not watertight, and a ray exactly through an edge slipped between two faces -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <translate z="1"/> <translate x="-1"/>
        </transform>
        <ref id="red"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate y="1" angle="180"/> <translate z="-1"/> <translate x="-1"/>
        </transform>
        <ref id="red"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate y="1" angle="90"/> <translate x="1"/> <translate x="-1"/>
        </transform>
        <ref id="red"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate y="1" angle="-90"/> <translate x="-1"/> <translate x="-1"/>
        </transform>
        <ref id="red"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate x="1" angle="-90"/> <translate y="1"/> <translate x="-1"/>
        </transform>
        <ref id="red"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate x="1" angle="90"/> <translate y="-1"/> <translate x="-1"/>
        </transform>
        <ref id="red"/>
    </shape>

    <!-- cube B, [0, 2] x [-1, 1] x [-1, 1]: its -x face coincides with A's +x face: six rectangles -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <translate z="1"/> <translate x="1"/>
        </transform>
        <ref id="blue"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate y="1" angle="180"/> <translate z="-1"/> <translate x="1"/>
        </transform>
        <ref id="blue"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate y="1" angle="90"/> <translate x="1"/> <translate x="1"/>
        </transform>
        <ref id="blue"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate y="1" angle="-90"/> <translate x="-1"/> <translate x="1"/>
        </transform>
        <ref id="blue"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate x="1" angle="-90"/> <translate y="1"/> <translate x="1"/>
        </transform>
        <ref id="blue"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.00001" y="1.00001"/> <rotate x="1" angle="90"/> <translate y="-1"/> <translate x="1"/>
        </transform>
        <ref id="blue"/>
    </shape>

    <!-- the floor, y = -1, touching both cubes' bottom faces -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="20"/> <rotate x="1" angle="-90"/> <translate y="-1"/>
        </transform>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.4, 0.4, 0.4"/>
            <rgb name="specular_reflectance" value="0"/>
        </bsdf>
    </shape>
</scene>
