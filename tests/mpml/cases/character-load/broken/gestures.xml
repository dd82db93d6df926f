<Gestures version="1" model="broken.model.xml"/>
