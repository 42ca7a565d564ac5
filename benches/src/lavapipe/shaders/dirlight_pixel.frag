layout(location = 2) in vec4 diffuse;
layout(location = 3) in vec4 ambient;
layout(location = 4) in vec3 normal;
layout(location = 5) in vec3 lightDir;
layout(location = 6) in vec3 halfVector;

void main()
{
	vec3 n,halfV;
	float NdotL,NdotHV;

	vec4 color = ambient;
	n = normalize(normal);
	NdotL = max(dot(n,lightDir),0.0);

	if (NdotL > 0.0) {
		color += diffuse * NdotL;
		halfV = normalize(halfVector);
		NdotHV = max(dot(n,halfV),0.0);
		color += gl.FrontMaterial.specular *
				gl.LightSource0.specular *
				pow(NdotHV, gl.FrontMaterial.shininess);
	}

	FragColor = color;
}
