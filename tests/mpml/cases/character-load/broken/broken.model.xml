<Model version="1" name="broken">
  <Joints>
    <Joint name="root"/>
    <Joint name="spine" parent="root" offset="0 0.5"/>
  </Joints>
</Model>
