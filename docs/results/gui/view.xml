<viewsettings>
  <scheme name="real world"/>
  <delay value="0"/>
  <snapshot file="ramp.png" time="40"/>
</viewsettings>
