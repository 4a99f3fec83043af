<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba: mitsuba/materials
     A material preview of Mitsuba's own BSDFs under the whitted integrator (Mitsuba's units): a
     row of seven spheres on a grey diffuse floor, from left to right
       plastic (red, a smooth coat: a mirror branch), roughplastic (blue, GGX 0.1),
       roughconductor (gold, GGX 0.2), principled (green, half metallic, a clearcoat),
       bumpmap (textures/bumps.png over a white plastic), blendbsdf (half diffuse orange, half a
       perfect mirror), mask (a checkerboard of opacity over a white roughplastic: see through the
       holes to the inside of the sphere's far side, the pass-through branch),
     lit at once by all four kinds of light Whitted meets here: an area light (a rectangle above
     the left), an environment map (textures/sky.exr: a sky with a sun 30 degrees up), a spot
     light from the right and a directional light from the front. -->
<scene version="3.0.0">
    <default name="width" value="512"/>
    <default name="height" value="192"/>
    <default name="spp" value="64"/>
    <default name="max_depth" value="6"/>

    <integrator type="whitted">
        <string name="units" value="mitsuba"/>
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="58"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 6.8" target="0, 0.3, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="gaussian"/>
        </film>
    </sensor>

    <!-- ==================== Lights ==================== -->
    <!-- An area light: a 1.5 x 1.5 rectangle 3.5 above the left half, facing down -->
    <shape type="rectangle" id="area-light">
        <transform name="to_world">
            <scale value="0.75"/>
            <rotate x="1" angle="90"/>
            <translate x="-2" y="3.5" z="1"/>
        </transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area">
            <rgb name="radiance" value="6, 5.6, 5"/>
        </emitter>
    </shape>

    <!-- The environment: a lat-long sky with a small sun 30 degrees up, behind the right -->
    <emitter type="envmap" id="sky">
        <string name="filename" value="../textures/sky.exr"/>
        <float name="scale" value="0.15"/>
    </emitter>

    <!-- A spot light from the right, on the three right-hand spheres -->
    <emitter type="spot" id="spot">
        <transform name="to_world">
            <lookat origin="5, 4, 3" target="2, 0.4, 0" up="0, 1, 0"/>
        </transform>
        <rgb name="intensity" value="40, 36, 30"/>
        <float name="cutoff_angle" value="22"/>
        <float name="beam_width" value="16"/>
    </emitter>

    <!-- A directional light from the front left, low: long shadows behind the spheres -->
    <emitter type="directional" id="sun">
        <vector name="direction" x="0.4" y="-0.6" z="-1"/>
        <rgb name="irradiance" value="0.9, 0.95, 1.1"/>
    </emitter>

    <!-- ==================== The floor ==================== -->
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale value="40"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.45"/>
        </bsdf>
    </shape>

    <!-- ==================== Seven spheres, radius 0.4, 1.05 apart ==================== -->
    <shape type="sphere" id="plastic">
        <point name="center" x="-3.15" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="plastic">
            <rgb name="diffuse_reflectance" value="0.7, 0.08, 0.06"/>
            <float name="int_ior" value="1.5"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="roughplastic">
        <point name="center" x="-2.1" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="roughplastic">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.1"/>
            <rgb name="diffuse_reflectance" value="0.08, 0.2, 0.7"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="roughconductor">
        <point name="center" x="-1.05" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="principled">
        <point name="center" x="0" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.15, 0.6, 0.2"/>
            <float name="metallic" value="0.5"/>
            <float name="roughness" value="0.35"/>
            <float name="clearcoat" value="0.6"/>
            <float name="clearcoat_gloss" value="0.8"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="bumpmap">
        <point name="center" x="1.05" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="bumpmap">
            <texture type="bitmap" name="bumps">
                <string name="filename" value="../textures/bumps.png"/>
                <boolean name="raw" value="true"/>
                <transform name="to_uv"><scale x="3" y="2"/></transform>
            </texture>
            <float name="scale" value="0.5"/>
            <bsdf type="plastic">
                <rgb name="diffuse_reflectance" value="0.8, 0.8, 0.75"/>
            </bsdf>
        </bsdf>
    </shape>

    <shape type="sphere" id="blendbsdf">
        <point name="center" x="2.1" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="blendbsdf">
            <float name="weight" value="0.5"/>
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.8, 0.4, 0.05"/>
            </bsdf>
            <bsdf type="conductor"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="mask">
        <point name="center" x="3.15" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="mask">
            <texture type="checkerboard" name="opacity">
                <float name="color0" value="0"/>
                <float name="color1" value="1"/>
                <transform name="to_uv"><scale x="8" y="4"/></transform>
            </texture>
            <bsdf type="twosided">
                <bsdf type="roughplastic">
                    <float name="alpha" value="0.2"/>
                    <rgb name="diffuse_reflectance" value="0.85, 0.85, 0.85"/>
                </bsdf>
            </bsdf>
        </bsdf>
    </shape>
</scene>
